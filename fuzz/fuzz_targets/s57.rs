//! Decodes the input as a base cell; when it holds a 0x00 0xFF 0x00 separator, the part after
//! it is applied as an update file.
#![no_main]

use std::path::Path;

use libfuzzer_sys::fuzz_target;

fuzz_target!(|data: &[u8]| {
    let split = data.windows(3).position(|w| w == [0x00, 0xFF, 0x00]);
    let (base, update) = match split {
        Some(i) => (&data[..i], Some(&data[i + 3..])),
        None => (data, None),
    };
    let name = Path::new("fuzz.001");
    let updates: Vec<(&Path, &[u8])> = update.map(|u| (name, u)).into_iter().collect();
    let _ = encroute_s57::decode_cell(Path::new("fuzz.000"), base, &updates);
});
