//! libFuzzer target: `palpate_fuzz::fk_json` on arbitrary bytes.
#![no_main]

libfuzzer_sys::fuzz_target!(|data: &[u8]| palpate_fuzz::fk_json(data));
