//! Walks every record, field, group and subfield the ISO 8211 reader finds in the input.
#![no_main]

use encroute_s57::iso8211::Reader;
use libfuzzer_sys::fuzz_target;

fuzz_target!(|data: &[u8]| {
    let Ok(reader) = Reader::new(data) else {
        return;
    };
    for record in reader.records() {
        let Ok(record) = record else { break };
        for field in record.fields() {
            for wide in [false, true] {
                let field = field.with_wide_text(wide);
                for sub in field.subfields() {
                    if sub.is_err() {
                        break;
                    }
                }
                for group in field.groups() {
                    let Ok(group) = group else { break };
                    for i in 0..field.desc().subfields().len() {
                        let _ = group.value(i);
                    }
                }
            }
        }
    }
});
