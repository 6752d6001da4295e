"""Reads a dynpush MCAP recording with the independent reader (PyPI `mcap`) and prints, as JSON,
what the tests compare with the match's summary: messages per topic, schema and encoding per
topic, log-time bounds, whether log times never go back within a channel, and whether each
channel's first messages validate against their JSON schema."""
import collections, json, sys

import jsonschema
from mcap.reader import make_reader

with open(sys.argv[1], "rb") as f:
    reader = make_reader(f)
    summary = reader.get_summary()
    counts = collections.Counter()
    schema_of, encoding_of = {}, {}
    last = {}
    backwards = collections.Counter()
    invalid = []
    lo, hi = None, None
    for schema, channel, message in reader.iter_messages():
        t = channel.topic
        counts[t] += 1
        schema_of[t] = schema.name
        encoding_of[t] = channel.message_encoding
        if t in last and message.log_time < last[t]:
            backwards[t] += 1
        last[t] = message.log_time
        lo = message.log_time if lo is None else min(lo, message.log_time)
        hi = message.log_time if hi is None else max(hi, message.log_time)
        if counts[t] <= 3:
            try:
                jsonschema.validate(json.loads(message.data), json.loads(schema.data))
            except Exception as e:  # noqa: BLE001 - reported, the test fails on it
                invalid.append(f"{t}: {str(e)[:300]}")
print(json.dumps({
    "counts": counts,
    "schemas": schema_of,
    "encodings": encoding_of,
    "log_start_ns": lo,
    "log_end_ns": hi,
    "backwards": backwards,
    "invalid": invalid,
    "statistics_messages": summary.statistics.message_count if summary and summary.statistics else None,
    "chunk_indexes": len(summary.chunk_indexes) if summary else 0,
}))
