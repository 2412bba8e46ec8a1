//! The answer of `plan batch`: one JSON line per row, in the rows' order, written as soon as
//! every row before it is answered.

use std::io::Write;

use encroute::fault::Fault;
use serde_json::{Map, Value};

use crate::failure::{Exit, Failure, OrExit};

/// Lines waiting for the rows before them, and the next row to write.
pub struct Lines<W: Write> {
    out: W,
    slots: Vec<Option<String>>,
    next: usize,
}

impl<W: Write> Lines<W> {
    /// Lines for `rows` rows, written to `out`.
    pub fn new(out: W, rows: usize) -> Self {
        Self {
            out,
            slots: vec![None; rows],
            next: 0,
        }
    }

    /// Keeps the answer of row `i` (0 = the first row of the file).
    pub fn answer(&mut self, i: usize, line: &Value) {
        if let Some(slot) = self.slots.get_mut(i) {
            *slot = Some(line.to_string());
        }
    }

    /// Writes every answered line that no unanswered row comes before, and flushes.
    ///
    /// # Errors
    /// An output failure (exit 6) when standard output cannot be written.
    pub fn flush(&mut self) -> Result<(), Failure> {
        while let Some(Some(line)) = self.slots.get_mut(self.next).map(Option::take) {
            writeln!(self.out, "{line}").or_exit(Exit::Output)?;
            self.next += 1;
        }
        self.out.flush().or_exit(Exit::Output)
    }
}

/// The line of a row that has a route: its id and line, then the metrics of `plan route
/// --json` under the same names (`route`).
pub fn route_line(id: &Value, line: u64, route: Value) -> Value {
    let mut map = match route {
        Value::Object(map) => map,
        _ => Map::new(),
    };
    map.insert("id".into(), id.clone());
    map.insert("line".into(), Value::from(line));
    Value::Object(map)
}

/// The line of a row without a route: its id and line, the sentence `plan route` prints for
/// it, the kind of failure and its exit-code class.
pub fn error_line(id: &Value, line: u64, fault: Fault, failure: &Failure) -> Value {
    let mut map = Map::new();
    map.insert("id".into(), id.clone());
    map.insert("line".into(), Value::from(line));
    map.insert("error".into(), Value::from(failure.to_string()));
    map.insert("kind".into(), Value::from(fault.name()));
    map.insert("exit".into(), Value::from(failure.exit as u8));
    Value::Object(map)
}

#[cfg(test)]
mod tests {
    use super::*;
    use serde_json::json;

    #[test]
    fn lines_come_out_in_row_order_once_the_rows_before_are_answered() {
        let mut out = Vec::new();
        {
            let mut lines = Lines::new(&mut out, 3);
            lines.answer(1, &json!({"id": "b"}));
            lines.flush().unwrap();
            lines.answer(0, &json!({"id": "a"}));
            lines.answer(2, &json!({"id": "c"}));
            lines.flush().unwrap();
        }
        assert_eq!(
            String::from_utf8(out).unwrap(),
            "{\"id\":\"a\"}\n{\"id\":\"b\"}\n{\"id\":\"c\"}\n"
        );
    }

    #[test]
    fn an_error_line_carries_the_sentence_and_its_class() {
        let f = Failure::msg(Exit::Route, "the goal cannot be reached");
        let line = error_line(&json!(7), 9, Fault::NoRoute, &f);
        assert_eq!(
            line,
            json!({"id": 7, "line": 9, "error": "the goal cannot be reached",
                   "kind": "no_route", "exit": 5})
        );
        let ok = route_line(&json!("a"), 2, json!({"distance_nm": 1.5}));
        assert_eq!(ok, json!({"id": "a", "line": 2, "distance_nm": 1.5}));
    }
}
