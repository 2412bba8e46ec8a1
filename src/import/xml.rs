//! The XML layer under GPX and RTZ: a stream of opened and closed elements with their
//! namespace, line and unqualified attributes, and of text, over quick-xml's reader. Entities
//! are the five predefined ones and character references; a document type's own entities are
//! refused, never expanded.

use quick_xml::escape::resolve_predefined_entity;
use quick_xml::events::{BytesStart, Event};
use quick_xml::name::ResolveResult;
use quick_xml::NsReader;

use super::{ImportError, RouteFormat};

/// The local name of the root element of an XML document, if its first bytes show one.
pub(super) fn root_name(bytes: &[u8]) -> Option<String> {
    let text = match std::str::from_utf8(bytes) {
        Ok(text) => text,
        Err(e) => std::str::from_utf8(bytes.get(..e.valid_up_to())?).ok()?,
    };
    let text = text.strip_prefix('\u{feff}').unwrap_or(text);
    let mut reader = quick_xml::Reader::from_str(text);
    loop {
        match reader.read_event().ok()? {
            Event::Start(e) | Event::Empty(e) => {
                return Some(e.local_name().into_inner().to_owned());
            }
            Event::Eof => return None,
            _ => {}
        }
    }
}

/// One element as it opens.
#[derive(Debug)]
pub(super) struct Element {
    /// Local name, without prefix.
    pub local: String,
    /// Namespace URI; `None` for an element in no namespace.
    pub ns: Option<String>,
    /// 1-based line of its `<`.
    pub line: u64,
    /// Its attributes without a prefix (local name, value with entities resolved).
    attrs: Vec<(String, String)>,
}

impl Element {
    /// The value of the unprefixed attribute `name`.
    pub fn attr(&self, name: &str) -> Option<&str> {
        self.attrs
            .iter()
            .find(|(n, _)| n == name)
            .map(|(_, v)| v.as_str())
    }
}

/// What the document holds next.
#[derive(Debug)]
pub(super) enum Item {
    /// An element opens (an empty element is an `Open` followed by a `Close`).
    Open(Element),
    /// The innermost open element closes.
    Close,
    /// Character data (entities resolved).
    Text(String),
    /// The root element has closed: the document is complete.
    Done,
}

/// An XML document read item by item.
pub(super) struct Doc<'a> {
    reader: NsReader<&'a [u8]>,
    text: &'a str,
    format: RouteFormat,
    /// Names of the open elements, outermost first.
    open: Vec<String>,
    close_next: bool,
    /// Line counting: the line at byte `counted`.
    counted: usize,
    line: u64,
}

impl<'a> Doc<'a> {
    /// The document in `bytes` and its root element, which must be named `root` (in any
    /// namespace: the caller checks it).
    pub fn with_root(
        bytes: &'a [u8],
        format: RouteFormat,
        root: &str,
    ) -> Result<(Self, Element), ImportError> {
        let mut doc = Self::new(bytes, format)?;
        let element = match doc.next()? {
            Item::Open(e) => e,
            // cannot happen: the first item of a document is its root element or an error.
            _ => {
                return Err(ImportError::not_a_route(
                    format,
                    None,
                    "it has no root element",
                ))
            }
        };
        if element.local != root {
            return Err(ImportError::not_a_route(
                format,
                Some(element.line),
                format!("its root element is <{}>, not <{root}>", element.local),
            ));
        }
        Ok((doc, element))
    }

    /// The document in `bytes`, which must be UTF-8 (a byte-order mark is skipped).
    pub fn new(bytes: &'a [u8], format: RouteFormat) -> Result<Self, ImportError> {
        let bytes = bytes.strip_prefix(b"\xEF\xBB\xBF").unwrap_or(bytes);
        let text = std::str::from_utf8(bytes).map_err(|e| {
            let before = bytes.get(..e.valid_up_to()).unwrap_or_default();
            let line = 1 + before.iter().filter(|&&b| b == b'\n').count() as u64;
            ImportError::syntax(
                format,
                Some(line),
                format!(
                    "byte {} is not UTF-8 text, and route files are read as UTF-8",
                    e.valid_up_to()
                ),
            )
        })?;
        Ok(Self {
            reader: NsReader::from_str(text),
            text,
            format,
            open: Vec::new(),
            close_next: false,
            counted: 0,
            line: 1,
        })
    }

    /// The 1-based line of byte `offset` (offsets asked for only grow, so counting is linear).
    fn line_at(&mut self, offset: usize) -> u64 {
        let offset = offset.min(self.text.len());
        if offset > self.counted {
            let more = self
                .text
                .as_bytes()
                .get(self.counted..offset)
                .unwrap_or_default();
            self.line += more.iter().filter(|&&b| b == b'\n').count() as u64;
            self.counted = offset;
        }
        self.line
    }

    fn syntax(&mut self, offset: u64, message: impl Into<String>) -> ImportError {
        let line = self.line_at(usize::try_from(offset).unwrap_or(usize::MAX));
        ImportError::syntax(self.format, Some(line), message)
    }

    /// The next item.
    ///
    /// # Errors
    /// [`ImportError::Syntax`] with the line for XML that is not well-formed, an unknown
    /// entity, or a document that ends before its root element closes.
    pub fn next(&mut self) -> Result<Item, ImportError> {
        if self.close_next {
            self.close_next = false;
            self.open.pop();
            return Ok(self.after_close());
        }
        loop {
            let start = self.reader.buffer_position();
            let (ns, event) = match self.reader.read_resolved_event() {
                Ok((ns, event)) => (resolved(ns), event),
                Err(e) => {
                    let at = self.reader.error_position();
                    return Err(self.syntax(at, e.to_string()));
                }
            };
            match event {
                Event::Start(e) => return self.open(&e, ns, start, false),
                Event::Empty(e) => return self.open(&e, ns, start, true),
                Event::End(_) => {
                    self.open.pop();
                    return Ok(self.after_close());
                }
                Event::Text(t) if !self.open.is_empty() => {
                    return Ok(Item::Text(t.xml10_content().into_owned()));
                }
                Event::CData(t) if !self.open.is_empty() => {
                    return Ok(Item::Text(t.xml10_content().into_owned()));
                }
                Event::GeneralRef(r) => {
                    let text = match r.resolve_char_ref() {
                        Ok(Some(c)) => c.to_string(),
                        Ok(None) => match resolve_predefined_entity(&r) {
                            Some(s) => s.to_owned(),
                            None => {
                                let name = r.into_inner().into_owned();
                                return Err(self.syntax(
                                    start,
                                    format!("the entity &{name}; is not one XML predefines"),
                                ));
                            }
                        },
                        Err(e) => return Err(self.syntax(start, e.to_string())),
                    };
                    if !self.open.is_empty() {
                        return Ok(Item::Text(text));
                    }
                }
                Event::Eof => {
                    return Err(match self.open.last() {
                        Some(name) => {
                            let message = format!("the document ends before </{name}>");
                            self.syntax(start, message)
                        }
                        None => self.syntax(start, "the document has no root element"),
                    })
                }
                _ => {}
            }
        }
    }

    fn after_close(&self) -> Item {
        if self.open.is_empty() {
            Item::Done
        } else {
            Item::Close
        }
    }

    fn open(
        &mut self,
        e: &BytesStart<'_>,
        ns: Option<String>,
        start: u64,
        empty: bool,
    ) -> Result<Item, ImportError> {
        let line = self.line_at(usize::try_from(start).unwrap_or(usize::MAX));
        let local = e.local_name().into_inner().to_owned();
        let mut attrs = Vec::new();
        for a in e.attributes() {
            let a = a.map_err(|err| {
                ImportError::syntax(self.format, Some(line), format!("element <{local}>: {err}"))
            })?;
            if a.key.prefix().is_some() {
                continue;
            }
            let value = a
                .normalized_value(quick_xml::XmlVersion::Implicit1_0)
                .map_err(|err| {
                    ImportError::syntax(
                        self.format,
                        Some(line),
                        format!("element <{local}>: {err}"),
                    )
                })?;
            attrs.push((
                a.key.local_name().into_inner().to_owned(),
                value.into_owned(),
            ));
        }
        self.open.push(local.clone());
        self.close_next = empty;
        Ok(Item::Open(Element {
            local,
            ns,
            line,
            attrs,
        }))
    }
}

fn resolved(ns: ResolveResult<'_>) -> Option<String> {
    match ns {
        ResolveResult::Bound(n) => Some(n.0.to_owned()),
        // An undeclared prefix: a namespace no reader here knows.
        ResolveResult::Unknown(prefix) => Some(format!("{prefix}:")),
        ResolveResult::Unbound => None,
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn items(xml: &str) -> Result<Vec<String>, ImportError> {
        let mut doc = Doc::new(xml.as_bytes(), RouteFormat::Gpx)?;
        let mut out = Vec::new();
        loop {
            match doc.next()? {
                Item::Open(e) => out.push(format!(
                    "<{}@{}{}>",
                    e.local,
                    e.line,
                    e.attr("a").map(|a| format!(" a={a}")).unwrap_or_default()
                )),
                Item::Close => out.push("/".into()),
                Item::Text(t) => out.push(t),
                Item::Done => return Ok(out),
            }
        }
    }

    #[test]
    fn elements_text_and_entities() {
        let got = items("<?xml version=\"1.0\"?>\n<r>\n<x:b xmlns:x=\"u\" a=\"1&amp;2\" x:a=\"no\"/>A&lt;&#66;</r>").unwrap();
        assert_eq!(got, ["<r@2>", "\n", "<b@3 a=1&2>", "/", "A", "<", "B"]);
    }

    #[test]
    fn malformed_documents_say_where() {
        let e = items("<r>\n<a></b></r>").unwrap_err();
        assert!(
            e.to_string()
                .starts_with("<bytes> is not well-formed XML (line 2): "),
            "{e}"
        );
        let e = items("<r>\n<a>").unwrap_err();
        assert_eq!(
            e.to_string(),
            "<bytes> is not well-formed XML (line 2): the document ends before </a>"
        );
        let e = items("<r>&ent;</r>").unwrap_err();
        assert_eq!(
            e.to_string(),
            "<bytes> is not well-formed XML (line 1): the entity &ent; is not one XML predefines"
        );
        let e = Doc::new(b"<r>\n\xff</r>", RouteFormat::Rtz).err().unwrap();
        assert_eq!(
            e.to_string(),
            "<bytes> is not well-formed XML (line 2): byte 4 is not UTF-8 text, and route files are read as UTF-8"
        );
    }
}
