#![no_main]
//! See `dynpush::decoders::refbox_script`.

libfuzzer_sys::fuzz_target!(|data: &[u8]| dynpush::decoders::refbox_script(data));
