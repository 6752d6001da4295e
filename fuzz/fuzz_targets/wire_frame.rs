#![no_main]
//! See `dynpush::decoders::wire_frame`.

libfuzzer_sys::fuzz_target!(|data: &[u8]| dynpush::decoders::wire_frame(data));
