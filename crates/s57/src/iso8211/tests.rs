use super::write::{FieldData, FileBuilder};
use super::*;

fn s57_like() -> FileBuilder {
    let mut f = FileBuilder::new();
    f.describe(
        "0001",
        "0100;&   ",
        "ISO/IEC 8211 Record Identifier",
        "",
        "(b12)",
    );
    f.describe(
        "DSID",
        "1600;&   ",
        "Data set identification field",
        "RCNM!RCID!EXPP!INTU!DSNM!EDTN!UPDN!UADT!ISDT!STED!PRSP!PSDN!PRED!PROF!AGEN!COMT",
        "(b11,b14,2b11,3A,2A(8),R(4),b11,2A,b11,b12,A)",
    );
    f.describe("ATTF", "2600;&-A ", "Attributes", "*ATTL!ATVL", "(b12,A)");
    f.describe(
        "SG2D",
        "2500;&   ",
        "2-D coordinate field",
        "*YCOO!XCOO",
        "(2b24)",
    );
    f.describe(
        "NEST",
        "1600;&   ",
        "Nested",
        "C!N1!N2!N3",
        "(A(2),3(I(5)))",
    );
    f
}

fn dsid() -> Vec<u8> {
    FieldData::new()
        .b11(10)
        .b14(1)
        .b11(1)
        .b11(4)
        .text("US4MD81M.000")
        .text("31")
        .text("0")
        .fixed("20250724")
        .fixed("20250724")
        .fixed("03.1")
        .b11(1)
        .text("2.0")
        .text("")
        .b11(2)
        .b12(550)
        .text("Produced by NOAA")
        .end()
}

#[test]
fn ddr_describes_fields_with_expanded_formats() {
    let bytes = s57_like().build();
    let r = Reader::new(&bytes).unwrap();
    let d = r.field_desc(b"DSID").unwrap();
    assert_eq!(d.structure(), b'1');
    assert_eq!(d.data_type(), b'6');
    assert_eq!(d.subfields().len(), 16);
    assert_eq!(d.index_of("EDTN"), Some(5));
    assert_eq!(
        d.subfields()[3].format(),
        Format::Binary { kind: 1, width: 1 }
    );
    assert_eq!(d.subfields()[7].format(), Format::Char(Some(8)));
    assert_eq!(d.subfields()[9].format(), Format::Real(Some(4)));
    assert_eq!(d.repeat_start(), None);
    assert_eq!(d.prefix_width(), None);
    let sg = r.field_desc(b"SG2D").unwrap();
    assert_eq!(sg.repeat_start(), Some(0));
    assert_eq!(sg.group_width(), Some(8));
    let n = r.field_desc(b"NEST").unwrap();
    assert_eq!(
        n.subfields().iter().map(|s| s.format()).collect::<Vec<_>>(),
        vec![
            Format::Char(Some(2)),
            Format::Integer(Some(5)),
            Format::Integer(Some(5)),
            Format::Integer(Some(5))
        ]
    );
    assert_eq!(r.field_desc(b"0001").unwrap().subfields()[0].label(), b"");
    assert!(r.control_field().is_some());
}

#[test]
fn reads_fixed_variable_and_ascii_subfields() {
    let mut f = s57_like();
    f.record(&[
        ("0001", FieldData::new().b12(1).end()),
        ("DSID", dsid()),
        ("NEST", FieldData::new().fixed("AB00012   34-0005").end()),
    ]);
    let bytes = f.build();
    let r = Reader::new(&bytes).unwrap();
    let recs: Vec<_> = r.records().collect::<Result<_>>().unwrap();
    assert_eq!(recs.len(), 1);
    let rec = recs[0];
    assert_eq!(rec.index(), 1);
    assert_eq!(rec.field_count(), 3);
    let dsid = rec.field(b"DSID").unwrap();
    assert_eq!(dsid.get("RCNM").unwrap(), Some(Value::UInt(10)));
    assert_eq!(
        dsid.get("DSNM").unwrap().unwrap().as_bytes(),
        b"US4MD81M.000"
    );
    assert_eq!(dsid.get("EDTN").unwrap().unwrap().as_u64(), Some(31));
    assert_eq!(dsid.get("ISDT").unwrap().unwrap().as_bytes(), b"20250724");
    assert_eq!(dsid.get("STED").unwrap().unwrap().as_f64(), Some(3.1));
    assert_eq!(dsid.get("PRED").unwrap().unwrap().as_bytes(), b"");
    assert_eq!(dsid.get("AGEN").unwrap(), Some(Value::UInt(550)));
    assert_eq!(
        dsid.get("COMT").unwrap().unwrap().as_bytes(),
        b"Produced by NOAA"
    );
    assert_eq!(dsid.get("NOPE").unwrap(), None);
    let all: Vec<_> = dsid.subfields().collect::<Result<_>>().unwrap();
    assert_eq!(all.len(), 16);
    let nest = rec.field(b"NEST").unwrap();
    let n: Vec<_> = (1..4)
        .map(|i| nest.value(i).unwrap().unwrap().as_i64())
        .collect();
    assert_eq!(n, vec![Some(12), Some(34), Some(-5)]);
}

#[test]
fn binary_data_is_never_split_on_terminator_bytes() {
    let mut f = s57_like();
    // 0x1E1E1E1E and 0x1F1F1F1F inside coordinates; the field ends with a value whose last
    // byte is a field terminator too.
    let coords = [
        (0x1E1E_1E1E, 0x1F1F_1F1F),
        (-1, 0x1E00_001E),
        (7, 0x0000_001E),
    ];
    let mut sg = FieldData::new();
    for (y, x) in coords {
        sg = sg.b24(y).b24(x);
    }
    f.record(&[("0001", FieldData::new().b12(2).end()), ("SG2D", sg.end())]);
    let bytes = f.build();
    let r = Reader::new(&bytes).unwrap();
    let rec = r.records().next().unwrap().unwrap();
    let sg = rec.field(b"SG2D").unwrap();
    let got: Vec<_> = sg
        .groups()
        .map(|g| {
            let g = g.unwrap();
            (
                g.get("YCOO").unwrap().unwrap(),
                g.get("XCOO").unwrap().unwrap(),
            )
        })
        .collect();
    let want: Vec<_> = coords
        .iter()
        .map(|&(y, x)| (Value::Int(i64::from(y)), Value::Int(i64::from(x))))
        .collect();
    assert_eq!(got, want);
    assert_eq!(sg.repeat_data().unwrap().len(), 24);
    assert_eq!(sg.subfields().count(), 6);
}

#[test]
fn repeated_variable_groups_and_wide_text() {
    let mut f = s57_like();
    f.record(&[
        ("0001", FieldData::new().b12(3).end()),
        (
            "ATTF",
            FieldData::new()
                .b12(116)
                .text("Chesapeake")
                .b12(87)
                .text("")
                .b12(133)
                .text("\u{7f}")
                .end(),
        ),
    ]);
    // UCS-2: the text contains a 0x1F byte as the high byte of U+1F00 and as the low byte
    // of U+011F, which must not end the subfield.
    let wide = FieldData::new()
        .b12(301)
        .text_ucs2("Ἀğ ok")
        .b12(300)
        .text_ucs2("é")
        .bytes(&[FIELD_TERMINATOR, 0])
        .into_bytes();
    f.record(&[("0001", FieldData::new().b12(4).end()), ("ATTF", wide)]);
    let bytes = f.build();
    let r = Reader::new(&bytes).unwrap();
    let recs: Vec<_> = r.records().collect::<Result<_>>().unwrap();
    let attf = recs[0].field(b"ATTF").unwrap();
    let vals: Vec<_> = attf
        .groups()
        .map(|g| {
            let g = g.unwrap();
            (
                g.get("ATTL").unwrap().unwrap().as_u64().unwrap(),
                g.get("ATVL").unwrap().unwrap().as_bytes().to_vec(),
            )
        })
        .collect();
    assert_eq!(
        vals,
        vec![
            (116, b"Chesapeake".to_vec()),
            (87, Vec::new()),
            (133, vec![0x7f])
        ]
    );
    let wide = recs[1].field(b"ATTF").unwrap().with_wide_text(true);
    let vals: Vec<_> = wide
        .groups()
        .map(|g| {
            let g = g.unwrap();
            let t = g.get("ATVL").unwrap().unwrap().as_bytes();
            let units: Vec<u16> = t
                .chunks_exact(2)
                .map(|c| u16::from_le_bytes([c[0], c[1]]))
                .collect();
            (
                g.get("ATTL").unwrap().unwrap().as_u64().unwrap(),
                String::from_utf16(&units).unwrap(),
            )
        })
        .collect();
    assert_eq!(vals, vec![(301, "Ἀğ ok".to_owned()), (300, "é".to_owned())]);
}

#[test]
fn reused_leader_and_zero_length_records() {
    let mut f = s57_like();
    let sg = |y: i32| FieldData::new().b24(y).b24(y + 1).end();
    f.record_with(
        b'R',
        false,
        &[("0001", FieldData::new().b12(1).end()), ("SG2D", sg(10))],
    );
    f.reused_record(&[FieldData::new().b12(2).end(), sg(20)]);
    f.reused_record(&[FieldData::new().b12(3).end(), sg(30)]);
    let bytes = f.build();
    let r = Reader::new(&bytes).unwrap();
    let ids: Vec<_> = r
        .records()
        .map(|rec| {
            let rec = rec.unwrap();
            let id = rec.field(b"0001").unwrap().value(0).unwrap().unwrap();
            let y = rec.field(b"SG2D").unwrap().get("YCOO").unwrap().unwrap();
            (id.as_u64().unwrap(), y.as_i64().unwrap())
        })
        .collect();
    assert_eq!(ids, vec![(1, 10), (2, 20), (3, 30)]);

    let mut f = s57_like();
    f.record_with(
        b'D',
        true,
        &[("0001", FieldData::new().b12(1).end()), ("SG2D", sg(5))],
    );
    f.record(&[("0001", FieldData::new().b12(2).end())]);
    let bytes = f.build();
    let r = Reader::new(&bytes).unwrap();
    let recs: Vec<_> = r.records().collect::<Result<_>>().unwrap();
    assert_eq!(recs.len(), 2);
    assert_eq!(recs[0].leader().record_length, 0);
    assert_eq!(
        recs[1].field(b"0001").unwrap().value(0).unwrap(),
        Some(Value::UInt(2))
    );
}

#[test]
fn malformed_format_controls_are_errors() {
    for formats in [
        "(9999(9999b11))",
        "(b13)",
        "(b11,Q)",
        "b11",
        "((b11)",
        "(B(7))",
        "(A(0))",
        "(0b11)",
        "(A,A)", // two formats, one label
    ] {
        let mut f = FileBuilder::new();
        f.describe("TEST", "1600;&   ", "Test", "ONE", formats);
        let bytes = f.build();
        match Reader::new(&bytes) {
            Err(Error::Format {
                kind: FormatErrorKind::BadFieldDescription(_),
                field: Some(tag),
                record: Some(0),
                ..
            }) => assert_eq!(tag, FieldTag(*b"TEST")),
            other => panic!("{formats}: {other:?}"),
        }
    }
}

#[test]
fn undescribed_fields_are_skipped_and_listed() {
    let mut f = s57_like();
    f.record(&[
        ("0001", FieldData::new().b12(1).end()),
        ("XXXX", FieldData::new().b12(7).end()),
        ("SG2D", FieldData::new().b24(-5).b24(6).end()),
    ]);
    f.record(&[("0001", FieldData::new().b12(2).end())]);
    let bytes = f.build();
    let r = Reader::new(&bytes).unwrap();
    let recs: Vec<_> = r.records().collect::<Result<_>>().unwrap();
    assert_eq!(recs.len(), 2);
    // The record is kept without the field; the fields after it are still read.
    let tags: Vec<&[u8]> = recs[0].fields().map(|f| f.tag()).collect();
    assert_eq!(tags, [&b"0001"[..], b"SG2D"]);
    assert_eq!(recs[0].field_count(), 3);
    let sg = recs[0].field(b"SG2D").unwrap();
    assert_eq!(sg.get("XCOO").unwrap(), Some(Value::Int(6)));
    let skipped = recs[0].skipped_fields();
    assert_eq!(skipped.len(), 1);
    match &skipped[0] {
        Error::Format {
            kind: FormatErrorKind::UndescribedField,
            record: Some(1),
            field: Some(tag),
            offset,
            ..
        } => {
            assert_eq!(*tag, FieldTag(*b"XXXX"));
            // The field's data starts 3 bytes (0001: b12 + FT) into the field area.
            assert_eq!(&bytes[*offset as usize..*offset as usize + 3], [7, 0, 0x1E]);
        }
        other => panic!("{other:?}"),
    }
    assert!(recs[1].skipped_fields().is_empty());
}

#[test]
fn a_field_outside_its_record_is_skipped_and_listed() {
    let mut f = s57_like();
    f.record(&[
        ("0001", FieldData::new().b12(1).end()),
        ("SG2D", FieldData::new().b24(-5).b24(6).end()),
    ]);
    let mut bytes = f.build();
    let start = Leader::parse(&bytes, 0).unwrap().record_length;
    let leader = Leader::parse(&bytes, start).unwrap();
    // The second entry's position: every digit 9, past the end of the field area.
    let entry = start + LEADER_LEN + leader.entry_len() + leader.size_tag + leader.size_length;
    bytes[entry..entry + leader.size_position].fill(b'9');
    let r = Reader::new(&bytes).unwrap();
    let rec = r.records().next().unwrap().unwrap();
    let tags: Vec<&[u8]> = rec.fields().map(|f| f.tag()).collect();
    assert_eq!(tags, [&b"0001"[..]]);
    match rec.skipped_fields().as_slice() {
        [Error::Format {
            kind: FormatErrorKind::UnexpectedEof { .. },
            record: Some(1),
            field: Some(tag),
            ..
        }] => assert_eq!(*tag, FieldTag(*b"SG2D")),
        other => panic!("{other:?}"),
    }
}

#[test]
fn a_malformed_directory_skips_only_its_record() {
    let mut f = s57_like();
    for id in 1..=3 {
        f.record(&[("0001", FieldData::new().b12(id).end())]);
    }
    let mut bytes = f.build();
    let ddr_len = Leader::parse(&bytes, 0).unwrap().record_length;
    let second = ddr_len + Leader::parse(&bytes, ddr_len).unwrap().record_length;
    let leader = Leader::parse(&bytes, second).unwrap();
    // The second record's directory no longer ends with a field terminator.
    bytes[second + leader.base_address - 1] = b'X';
    let r = Reader::new(&bytes).unwrap();
    let mut records = r.records();
    let ids: Vec<Result<u64>> = records
        .by_ref()
        .map(|rec| {
            rec.map(|rec| {
                let f = rec.field(b"0001").unwrap();
                f.value(0).unwrap().and_then(|v| v.as_u64()).unwrap()
            })
        })
        .collect();
    assert!(!records.stopped());
    assert_eq!(ids.len(), 3);
    assert_eq!(ids[0].as_ref().ok(), Some(&1));
    assert!(matches!(
        ids[1],
        Err(Error::Format {
            kind: FormatErrorKind::BadDirectory(_),
            record: Some(2),
            ..
        })
    ));
    assert_eq!(ids[2].as_ref().ok(), Some(&3));

    // A malformed leader stops the iteration: where the next record starts is unknown.
    bytes[second] = b'x';
    let r = Reader::new(&bytes).unwrap();
    let mut records = r.records();
    assert!(records.next().unwrap().is_ok());
    assert!(records.next().unwrap().is_err());
    assert!(records.stopped());
    assert!(records.next().is_none());
}

#[test]
fn short_data_is_an_error() {
    // SG2D whose last pair is cut: the error names the field and the offset.
    let mut f = s57_like();
    let short = FieldData::new().b24(1).b24(2).b24(3).end();
    f.record(&[("SG2D", short)]);
    let bytes = f.build();
    let r = Reader::new(&bytes).unwrap();
    let rec = r.records().next().unwrap().unwrap();
    let sg = rec.field(b"SG2D").unwrap();
    let groups: Vec<_> = sg.groups().collect();
    assert_eq!(groups.len(), 2);
    match &groups[1] {
        Err(Error::Format {
            field,
            offset,
            kind,
            ..
        }) => {
            assert_eq!(*field, Some(FieldTag(*b"SG2D")));
            assert_eq!(*offset as usize, sg.offset() + 8);
            assert_eq!(
                *kind,
                FormatErrorKind::UnexpectedEof {
                    needed: 8,
                    available: 4
                }
            );
        }
        other => panic!("{other:?}"),
    }
}

#[test]
fn every_truncation_and_flip_fails_cleanly() {
    let mut f = s57_like();
    f.record(&[("0001", FieldData::new().b12(1).end()), ("DSID", dsid())]);
    f.record(&[
        ("0001", FieldData::new().b12(2).end()),
        ("ATTF", FieldData::new().b12(116).text("x").end()),
        ("SG2D", FieldData::new().b24(1).b24(2).end()),
    ]);
    let bytes = f.build();
    let walk = |b: &[u8]| -> usize {
        let Ok(r) = Reader::new(b) else { return 0 };
        let mut n = 0;
        for rec in r.records() {
            let Ok(rec) = rec else { break };
            for field in rec.fields() {
                n += field.subfields().count();
                for g in field.groups().flatten() {
                    for i in 0..field.desc().subfields().len() {
                        let _ = g.value(i);
                    }
                }
            }
        }
        n
    };
    assert!(walk(&bytes) > 20);
    for cut in 0..bytes.len() {
        walk(&bytes[..cut]);
    }
    for i in 0..bytes.len() {
        for v in [0u8, b'0', b'9', 0x1E, 0x1F, 0xFF, b'R', b'('] {
            let mut b = bytes.clone();
            b[i] = v;
            walk(&b);
        }
    }
}

#[test]
fn reads_every_record_of_a_real_cell() {
    let path = concat!(
        env!("CARGO_MANIFEST_DIR"),
        "/../../tests/data/noaa/US5AK5QG/US5AK5QG.000"
    );
    let bytes = std::fs::read(path).unwrap();
    let r = Reader::new(&bytes).unwrap();
    assert_eq!(r.field_descs().len(), 15);
    let mut counts = std::collections::HashMap::new();
    let mut coords = 0;
    for rec in r.records() {
        let rec = rec.unwrap();
        let second = rec.fields().nth(1).unwrap();
        *counts.entry(second.tag().to_vec()).or_insert(0) += 1;
        if let Some(sg) = rec.field(b"SG2D") {
            let w = sg.desc().group_width().unwrap();
            assert_eq!(sg.repeat_data().unwrap().len() % w, 0);
            coords += sg.groups().count();
        }
    }
    assert_eq!(counts[&b"DSID".to_vec()], 1);
    assert_eq!(counts[&b"DSPM".to_vec()], 1);
    // Counted independently with a 20-line Python reader of the same file.
    assert_eq!(counts[&b"VRID".to_vec()], 1200);
    assert_eq!(counts[&b"FRID".to_vec()], 527);
    assert_eq!(coords, 9167);
}
