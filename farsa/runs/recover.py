"""`python -m farsa.recover FILE [OUT]`: rewrite a torn MCAP file as a valid, indexed one.

Reads every record up to the tear and writes them again with a summary and index. With
no OUT the file is replaced (atomically), and the torn original is kept as FILE.torn.
"""

from __future__ import annotations

import argparse
import os
import pathlib
import shutil
import sys

from mcap.records import Attachment, Channel, Message, Metadata, Schema
from mcap.writer import Writer

from ..errors import FarsaError
from ..runread import read_records


def recover(source: pathlib.Path, target: pathlib.Path | None = None) -> tuple[pathlib.Path, int]:
    """Write source's readable records to target (default: in place); returns (path, messages)."""
    if not source.is_file():
        raise FarsaError(f"no such file: {source}")
    out = target or source.with_name(f".{source.name}.recovering")
    schemas, channels, count = {}, {}, 0
    with open(out, "wb") as stream:
        writer = Writer(stream)
        writer.start(profile="farsa", library="farsa.recover")
        for record in read_records(source):
            if isinstance(record, Schema):
                schemas[record.id] = writer.register_schema(record.name, record.encoding, record.data)
            elif isinstance(record, Channel):
                channels[record.id] = writer.register_channel(record.topic, record.message_encoding,
                                                              schemas.get(record.schema_id, 0), dict(record.metadata))
            elif isinstance(record, Message):
                writer.add_message(channels[record.channel_id], record.log_time, record.data, record.publish_time,
                                   record.sequence)
                count += 1
            elif isinstance(record, Metadata):
                writer.add_metadata(record.name, dict(record.metadata))
            elif isinstance(record, Attachment):
                writer.add_attachment(record.create_time, record.log_time, record.name, record.media_type, record.data)
        writer.finish()
        stream.flush()
        os.fsync(stream.fileno())
    if target is None:
        shutil.copy2(source, source.with_name(source.name + ".torn"))
        os.replace(out, source)
        out = source
    return out, count


def main(argv=None) -> None:
    parser = argparse.ArgumentParser(prog="python -m farsa.recover", description=__doc__.splitlines()[0])
    parser.add_argument("file", type=pathlib.Path)
    parser.add_argument("out", type=pathlib.Path, nargs="?")
    args = parser.parse_args(argv)
    try:
        path, count = recover(args.file, args.out)
    except FarsaError as err:
        print(f"farsa.recover: error: {err}", file=sys.stderr)
        sys.exit(2)
    print(f"wrote {path}: {count} messages")


if __name__ == "__main__":
    main()
