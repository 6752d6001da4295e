#![no_main]
//! See `dynpush::decoders::scenario_file`.

libfuzzer_sys::fuzz_target!(|data: &[u8]| dynpush::decoders::scenario_file(data));
