//! libFuzzer target: `palpate_fuzz::stl` on arbitrary bytes.
#![no_main]

libfuzzer_sys::fuzz_target!(|data: &[u8]| palpate_fuzz::stl(data));
