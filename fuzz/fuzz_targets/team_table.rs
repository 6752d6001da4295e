#![no_main]
//! See `dynpush::decoders::team_table`.

libfuzzer_sys::fuzz_target!(|data: &[u8]| dynpush::decoders::team_table(data));
