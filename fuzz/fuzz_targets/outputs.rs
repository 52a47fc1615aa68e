//! LIGGGHTS output parsers (log and screen with their thermo tables,
//! `fix print` series, dumps) on arbitrary bytes: they return a value or an
//! error, never panic, never hang.
#![no_main]

use libfuzzer_sys::fuzz_target;

fuzz_target!(|data: &[u8]| {
    let text = String::from_utf8_lossy(data);
    let _ = ft4cal::parse::parse_log(&text);
    let _ = ft4cal::parse::parse_print(&text);
    let _ = ft4cal::parse::parse_dump(&text);
});
