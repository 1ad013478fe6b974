#!/usr/bin/python3
"""mcapread: a small reader of MCAP files (https://mcap.dev/spec, version 0), for
swarmsearch's recording.mcap (docs/RECORDING.md) and any other MCAP file.

    from mcapread import McapReader, McapError
    r = McapReader("run/recording.mcap")      # reads and checks the magic, footer, summary
    r.header                                  # Header(profile, library)
    r.channels                                # {channel id: Channel(id, schema_id, topic, ...)}
    r.schemas                                 # {schema id: Schema(id, name, encoding, data)}
    r.statistics                              # Statistics(message_count, ..., channel_message_counts)
    r.metadata()                              # {record name: {key: value}}
    for channel, msg in r.messages(topics=["/uav1/probability"]):
        msg.log_time, msg.sequence, msg.data  # ns, u32, bytes
    r.verify()                                # every CRC and every index against the data

What it reads: chunked or unchunked files, chunk compression "" (none) and "zstd"
(Debian's python3-zstandard), the summary section (schemas, channels, chunk indexes,
statistics, metadata indexes, summary offsets) and the message indexes after each chunk.
messages() uses the chunk indexes and message indexes when the file has them (only the
chunks that hold a wanted channel are decompressed) and otherwise walks the data section;
messages come in log_time order (ties: file order), as the spec asks of indexed readers.

A file cut short (no closing magic: its writer died) is recovered as `mcap recover`
does: r.recovered is True and the file is read up to its last whole record, by a
linear scan (no summary); its chunks' CRCs are still checked.

What it checks, raising McapError (a file is data, not an expected outcome of the
program: a damaged one is an error): the leading magic, every record length against the file size, the summary
CRC of the footer when the file is opened, the CRC of every chunk it decompresses; and in
verify() also the data section CRC of the DataEnd record, that each chunk index points at
a chunk record with its times, sizes and compression, that each message index entry
points at a message of its channel with its log time, and that the statistics count the
messages there are. A CRC of zero means "not computed" (the spec) and is not checked.
Misuse (an unknown topic asked for) raises ValueError.
"""
import struct
import zlib
from dataclasses import dataclass, field

MAGIC = b"\x89MCAP0\r\n"

# Record opcodes (spec, "Records").
HEADER, FOOTER, SCHEMA, CHANNEL, MESSAGE, CHUNK, MESSAGE_INDEX, CHUNK_INDEX = range(1, 9)
ATTACHMENT, ATTACHMENT_INDEX, STATISTICS, METADATA, METADATA_INDEX, SUMMARY_OFFSET, DATA_END = range(9, 16)

FOOTER_SIZE = 1 + 8 + 8 + 8 + 4  # opcode, length, summary_start, summary_offset_start, summary_crc


class McapError(Exception):
    """The file is not a valid MCAP file: bad magic, truncated, CRC mismatch, bad index."""


@dataclass
class Header:
    profile: str
    library: str


@dataclass
class Schema:
    id: int
    name: str
    encoding: str
    data: bytes


@dataclass
class Channel:
    id: int
    schema_id: int
    topic: str
    message_encoding: str
    metadata: dict


@dataclass
class Message:
    channel_id: int
    sequence: int
    log_time: int  # ns
    publish_time: int  # ns
    data: bytes


@dataclass
class ChunkIndex:
    message_start_time: int
    message_end_time: int
    chunk_start_offset: int  # of the Chunk record, from the start of the file
    chunk_length: int  # of the Chunk record, opcode and length included
    message_index_offsets: dict  # {channel id: offset of its MessageIndex record}
    message_index_length: int
    compression: str
    compressed_size: int
    uncompressed_size: int


@dataclass
class Statistics:
    message_count: int
    schema_count: int
    channel_count: int
    attachment_count: int
    metadata_count: int
    chunk_count: int
    message_start_time: int
    message_end_time: int
    channel_message_counts: dict = field(default_factory=dict)


@dataclass
class MetadataIndex:
    offset: int
    length: int
    name: str


class _Cursor:
    """Reads the spec's primitive types from a bytes-like buffer; every read past the end
    of the buffer is an McapError naming what was being read (a truncated record)."""

    def __init__(self, buf, pos=0, end=None, what="record"):
        self.buf, self.pos = buf, pos
        self.end = len(buf) if end is None else end
        self.what = what

    def take(self, n):
        if n < 0 or self.pos + n > self.end:
            raise McapError(f"truncated {self.what}: {n} bytes wanted at offset {self.pos}, "
                            f"{self.end - self.pos} left")
        b = self.buf[self.pos:self.pos + n]
        self.pos += n
        return bytes(b)

    def _unpack(self, fmt, n):
        return struct.unpack("<" + fmt, self.take(n))[0]

    def u8(self):
        return self._unpack("B", 1)

    def u16(self):
        return self._unpack("H", 2)

    def u32(self):
        return self._unpack("I", 4)

    def u64(self):
        return self._unpack("Q", 8)

    def string(self):
        try:
            return self.take(self.u32()).decode("utf-8")
        except UnicodeDecodeError as e:
            raise McapError(f"invalid UTF-8 string in {self.what} at offset {self.pos}: {e}") from None

    def bytes32(self):
        return self.take(self.u32())

    def string_map(self):
        n = self.u32()
        sub = _Cursor(self.buf, self.pos, self.pos + n, self.what)
        if sub.end > self.end:
            raise McapError(f"truncated {self.what}: map of {n} bytes at offset {self.pos}")
        out = {}
        while sub.pos < sub.end:
            k = sub.string()
            out[k] = sub.string()
        self.pos = sub.end
        return out

    def u16_u64_map(self):
        n = self.u32()
        if self.pos + n > self.end or n % 10:
            raise McapError(f"bad {self.what}: map of {n} bytes at offset {self.pos}")
        out = {}
        for _ in range(n // 10):
            k = self.u16()
            out[k] = self.u64()
        return out


def _records(buf, start, end, what):
    """(opcode, content start, content end, record start) of each record in buf[start:end]."""
    pos = start
    while pos < end:
        if pos + 9 > end:
            raise McapError(f"truncated {what}: a record header at offset {pos} runs past offset {end}")
        op, n = struct.unpack_from("<BQ", buf, pos)
        if pos + 9 + n > end:
            raise McapError(f"truncated {what}: record opcode 0x{op:02x} at offset {pos} has length {n}, "
                            f"only {end - pos - 9} bytes left")
        yield op, pos + 9, pos + 9 + n, pos
        pos += 9 + n


def last_whole_record_end(buf):
    """The offset just past the last whole record of a file cut short (its writer died):
    records are walked from the header on; the walk stops at a torn record or at a
    DataEnd (the writer died writing the summary). Raises McapError without a header."""
    pos, end = len(MAGIC), len(MAGIC)
    while len(buf) - pos >= 9:
        op, n = struct.unpack_from("<BQ", buf, pos)
        if n > len(buf) - pos - 9 or op == DATA_END:
            break
        pos += 9 + n
        end = pos
    if end == len(MAGIC):
        raise McapError("truncated: not even the Header record is whole")
    return end


def _parse_message(c):
    return Message(c.u16(), c.u32(), c.u64(), c.u64(), c.take(c.end - c.pos))


def _parse_schema(c):
    return Schema(c.u16(), c.string(), c.string(), c.bytes32())


def _parse_channel(c):
    return Channel(c.u16(), c.u16(), c.string(), c.string(), c.string_map())


def _parse_chunk_index(c):
    return ChunkIndex(c.u64(), c.u64(), c.u64(), c.u64(), c.u16_u64_map(), c.u64(), c.string(), c.u64(), c.u64())


def _parse_statistics(c):
    return Statistics(c.u64(), c.u16(), c.u32(), c.u32(), c.u32(), c.u32(), c.u64(), c.u64(), c.u16_u64_map())


def _decompress(compression, data, size, where):
    if compression == "":
        out = data
    elif compression == "zstd":
        import zstandard  # Debian python3-zstandard
        try:
            out = zstandard.ZstdDecompressor().decompress(data, max_output_size=size)
        except zstandard.ZstdError as e:
            raise McapError(f"chunk at offset {where}: zstd: {e}") from None
    else:
        raise McapError(f"chunk at offset {where}: compression '{compression}' is not supported (only '' and zstd)")
    if len(out) != size:
        raise McapError(f"chunk at offset {where}: {len(out)} bytes after decompression, the chunk says {size}")
    return out


@dataclass
class _Chunk:
    offset: int  # of the Chunk record
    message_start_time: int
    message_end_time: int
    uncompressed_size: int
    uncompressed_crc: int
    compression: str
    records: bytes  # compressed
    end: int  # offset just past the record


class McapReader:
    """One MCAP file, read into memory (recordings are tens of MB at most)."""

    def __init__(self, path):
        self.path = path
        with open(path, "rb") as f:
            self.buf = f.read()
        b = self.buf
        if len(b) < len(MAGIC) or b[:len(MAGIC)] != MAGIC:
            raise McapError(f"{path}: not an MCAP file (no magic at the start)")
        self.header = self._read_header()
        self.schemas, self.channels, self.chunk_indexes = {}, {}, []
        self.statistics, self.metadata_indexes, self.summary_offsets = None, [], {}
        # A file without the closing magic (its writer died) is recovered: read up to its
        # last whole record, as `mcap recover` does. Chunk CRCs are still checked.
        self.recovered = len(b) < 2 * len(MAGIC) + FOOTER_SIZE or b[-len(MAGIC):] != MAGIC
        if self.recovered:
            self.summary_start, self.summary_offset_start = 0, 0
            self.footer_offset = last_whole_record_end(b)
        else:
            self._read_footer_and_summary()
        if not self.channels:  # no summary: the schemas and channels from the data section
            for op, rec in self._scan():
                if op == SCHEMA:
                    self.schemas.setdefault(rec.id, rec)
                elif op == CHANNEL:
                    self.channels.setdefault(rec.id, rec)

    # ----------------------------------------------------------------- file structure

    def _read_header(self):
        b = self.buf
        op, start, end, _ = next(_records(b, len(MAGIC), len(b), "header"))
        if op != HEADER:
            raise McapError(f"{self.path}: the first record is opcode 0x{op:02x}, not a Header")
        c = _Cursor(b, start, end, "header")
        return Header(c.string(), c.string())

    def _read_footer_and_summary(self):
        b = self.buf
        self.footer_offset = fo = len(b) - len(MAGIC) - FOOTER_SIZE
        op, n = struct.unpack_from("<BQ", b, fo)
        if op != FOOTER or n != FOOTER_SIZE - 9:
            raise McapError(f"{self.path}: truncated or damaged: no Footer record before the closing magic")
        summary_start, summary_offset_start, summary_crc = struct.unpack_from("<QQI", b, fo + 9)
        self.summary_start, self.summary_offset_start = summary_start, summary_offset_start
        if summary_start == 0:
            return
        if not len(MAGIC) < summary_start <= fo:
            raise McapError(f"{self.path}: footer: summary_start {summary_start} outside the file")
        if summary_crc != 0:
            crc = zlib.crc32(b[summary_start:fo + FOOTER_SIZE - 4])
            if crc != summary_crc:
                raise McapError(f"{self.path}: summary CRC mismatch (footer says 0x{summary_crc:08x}, "
                                f"the summary section has 0x{crc:08x})")
        for op, start, end, _ in _records(b, summary_start, fo, "summary section"):
            c = _Cursor(b, start, end, f"summary record 0x{op:02x}")
            if op == SCHEMA:
                s = _parse_schema(c)
                self.schemas[s.id] = s
            elif op == CHANNEL:
                ch = _parse_channel(c)
                self.channels[ch.id] = ch
            elif op == CHUNK_INDEX:
                self.chunk_indexes.append(_parse_chunk_index(c))
            elif op == STATISTICS:
                self.statistics = _parse_statistics(c)
            elif op == METADATA_INDEX:
                self.metadata_indexes.append(MetadataIndex(c.u64(), c.u64(), c.string()))
            elif op == SUMMARY_OFFSET:
                g = c.u8()
                self.summary_offsets[g] = (c.u64(), c.u64())
        self.chunk_indexes.sort(key=lambda ci: (ci.message_start_time, ci.chunk_start_offset))

    def _data_end(self):
        """Where the data section ends: the summary, else the footer."""
        return self.summary_start or self.footer_offset

    def _scan(self, verify=False):
        """(opcode, parsed record) of each record of the data section in file order, the
        records of chunks included (decompressed); with verify, also Chunk records
        themselves (as _Chunk) and the DataEnd CRC checked."""
        b = self.buf
        first = next(_records(b, len(MAGIC), len(b), "header"))
        for op, start, end, at in _records(b, first[2], self._data_end(), "data section"):
            c = _Cursor(b, start, end, f"record 0x{op:02x} at offset {at}")
            if op == CHUNK:
                ch = self._parse_chunk(c, at, end)
                if verify:
                    yield CHUNK, ch
                data = self._chunk_records(ch)
                for op2, s2, e2, at2 in _records(data, 0, len(data), f"chunk at offset {at}"):
                    rec = self._parse_plain(op2, _Cursor(data, s2, e2, f"record in chunk at offset {at}"))
                    if rec is not None:
                        yield op2, rec
            elif op == DATA_END:
                if verify:
                    crc = c.u32()
                    if crc != 0 and zlib.crc32(b[:at]) != crc:
                        raise McapError(f"{self.path}: data section CRC mismatch (DataEnd says 0x{crc:08x}, "
                                        f"the data section has 0x{zlib.crc32(b[:at]):08x})")
                    yield DATA_END, crc
                return
            else:
                rec = self._parse_plain(op, c)
                if rec is not None:
                    yield op, rec
        if verify and not self.recovered:
            raise McapError(f"{self.path}: no DataEnd record at the end of the data section")

    @staticmethod
    def _parse_plain(op, c):
        if op == MESSAGE:
            return _parse_message(c)
        if op == SCHEMA:
            return _parse_schema(c)
        if op == CHANNEL:
            return _parse_channel(c)
        if op == METADATA:
            return (c.string(), c.string_map())
        return None  # attachments, indexes, unknown opcodes: not needed here (the spec: skip)

    def _parse_chunk(self, c, at, end):
        ch = _Chunk(at, c.u64(), c.u64(), c.u64(), c.u32(), c.string(), b"", end)
        ch.records = c.take(c.u64())
        return ch

    def _chunk_records(self, ch):
        data = _decompress(ch.compression, ch.records, ch.uncompressed_size, ch.offset)
        if ch.uncompressed_crc != 0 and zlib.crc32(data) != ch.uncompressed_crc:
            raise McapError(f"{self.path}: CRC mismatch in the chunk at offset {ch.offset} "
                            f"(chunk says 0x{ch.uncompressed_crc:08x}, its records have 0x{zlib.crc32(data):08x})")
        return data

    def _chunk_at(self, ci):
        b = self.buf
        if ci.chunk_start_offset + ci.chunk_length > len(b):
            raise McapError(f"{self.path}: chunk index points past the end of the file "
                            f"(offset {ci.chunk_start_offset}, length {ci.chunk_length})")
        op, n = struct.unpack_from("<BQ", b, ci.chunk_start_offset)
        if op != CHUNK or 9 + n != ci.chunk_length:
            raise McapError(f"{self.path}: chunk index points at offset {ci.chunk_start_offset}, "
                            f"where there is no chunk of {ci.chunk_length} bytes")
        start = ci.chunk_start_offset + 9
        return self._parse_chunk(_Cursor(b, start, start + n, f"chunk at offset {ci.chunk_start_offset}"),
                                 ci.chunk_start_offset, start + n)

    def message_index(self, ci):
        """The MessageIndex records after a chunk: {channel id: [(log_time, offset in the
        uncompressed chunk records)]}."""
        out = {}
        for cid, off in ci.message_index_offsets.items():
            if off + 9 > len(self.buf):
                raise McapError(f"{self.path}: message index offset {off} past the end of the file")
            op, n = struct.unpack_from("<BQ", self.buf, off)
            if op != MESSAGE_INDEX:
                raise McapError(f"{self.path}: message index offset {off} of channel {cid} is no MessageIndex")
            c = _Cursor(self.buf, off + 9, off + 9 + n, f"message index at offset {off}")
            if c.end > len(self.buf):
                raise McapError(f"truncated message index at offset {off}")
            if c.u16() != cid:
                raise McapError(f"{self.path}: message index at offset {off} is not of channel {cid}")
            m = c.u32()
            if m % 16 or c.pos + m > c.end:
                raise McapError(f"{self.path}: bad message index at offset {off}")
            out[cid] = [struct.unpack_from("<QQ", self.buf, c.pos + 16 * i) for i in range(m // 16)]
        return out

    # ----------------------------------------------------------------- public

    def topics(self):
        """{topic: channel} of every channel."""
        return {ch.topic: ch for ch in self.channels.values()}

    def metadata(self):
        """{name: {key: value}} of every Metadata record (via the metadata indexes if any)."""
        out = {}
        if self.metadata_indexes:
            for mi in self.metadata_indexes:
                op, start, end, _ = next(_records(self.buf, mi.offset, mi.offset + mi.length, "metadata"))
                if op != METADATA:
                    raise McapError(f"{self.path}: metadata index '{mi.name}' points at no Metadata record")
                c = _Cursor(self.buf, start, end, "metadata")
                name, kv = c.string(), c.string_map()
                out[name] = kv
            return out
        for op, rec in self._scan():
            if op == METADATA:
                out[rec[0]] = rec[1]
        return out

    def messages(self, topics=None):
        """(channel, Message) of the messages of the given topics (all if None), in
        log_time order (file order for equal times)."""
        ids = self._channel_ids(topics)
        found = []
        if self.chunk_indexes:
            for ci in self.chunk_indexes:
                if ids is not None and not (ids & set(ci.message_index_offsets)):
                    continue
                ch = self._chunk_at(ci)
                data = self._chunk_records(ch)
                if ids is not None and ci.message_index_offsets:
                    index = self.message_index(ci)
                    offsets = sorted(off for cid in ids for _, off in index.get(cid, []))
                    recs = (self._record_at(data, off, ci) for off in offsets)
                else:
                    recs = ((op, _Cursor(data, s, e, "chunk record")) for op, s, e, _ in
                            _records(data, 0, len(data), f"chunk at offset {ci.chunk_start_offset}"))
                for op, c in recs:
                    if op == MESSAGE:
                        m = _parse_message(c)
                        if ids is None or m.channel_id in ids:
                            found.append(m)
            # a chunk-indexed file is read through its indexes only: a message outside every
            # chunk (which no index lists; writers do not mix the two) is not returned
        else:
            found = [rec for op, rec in self._scan() if op == MESSAGE and (ids is None or rec.channel_id in ids)]
        found.sort(key=lambda m: m.log_time)  # stable: file order for ties
        for m in found:
            if m.channel_id not in self.channels:
                raise McapError(f"{self.path}: message on unknown channel {m.channel_id}")
            yield self.channels[m.channel_id], m

    def _record_at(self, data, off, ci):
        if off + 9 > len(data):
            raise McapError(f"{self.path}: message index offset {off} past the end of the chunk at "
                            f"{ci.chunk_start_offset}")
        op, n = struct.unpack_from("<BQ", data, off)
        if off + 9 + n > len(data):
            raise McapError(f"truncated record at offset {off} in the chunk at {ci.chunk_start_offset}")
        return op, _Cursor(data, off + 9, off + 9 + n, "chunk record")

    def _channel_ids(self, topics):
        if topics is None:
            return None
        by_topic = self.topics()
        unknown = [t for t in topics if t not in by_topic]
        if unknown:
            raise ValueError(f"{self.path}: no channel for topic(s) {', '.join(unknown)}")
        return {by_topic[t].id for t in topics}

    def verify(self):
        """Checks the whole file (see the module doc); returns the number of messages.
        Raises McapError at the first fault found."""
        chunks, count, counts = {}, 0, {}
        saw_end = False
        for op, rec in self._scan(verify=True):
            if op == CHUNK:
                chunks[rec.offset] = rec
            elif op == MESSAGE:
                count += 1
                counts[rec.channel_id] = counts.get(rec.channel_id, 0) + 1
                if rec.channel_id not in self.channels:
                    raise McapError(f"{self.path}: message on channel {rec.channel_id}, which has no Channel record")
            elif op == DATA_END:
                saw_end = True
        if not saw_end and not self.recovered:
            raise McapError(f"{self.path}: no DataEnd record")
        if self.chunk_indexes and len(self.chunk_indexes) != len(chunks):  # chunk indexes are optional
            raise McapError(f"{self.path}: {len(chunks)} chunks in the data section, "
                            f"{len(self.chunk_indexes)} chunk indexes in the summary")
        for ci in self.chunk_indexes:
            ch = chunks.get(ci.chunk_start_offset)
            if ch is None:
                raise McapError(f"{self.path}: chunk index points at offset {ci.chunk_start_offset}: no chunk there")
            if (ch.end - ch.offset, ch.message_start_time, ch.message_end_time, ch.compression,
                    len(ch.records), ch.uncompressed_size) != (
                    ci.chunk_length, ci.message_start_time, ci.message_end_time, ci.compression,
                    ci.compressed_size, ci.uncompressed_size):
                raise McapError(f"{self.path}: chunk index of the chunk at {ci.chunk_start_offset} "
                                f"does not match the chunk")
            data = self._chunk_records(ch)
            for cid, entries in self.message_index(ci).items():
                for t, off in entries:
                    op, c = self._record_at(data, off, ci)
                    m = _parse_message(c) if op == MESSAGE else None
                    if m is None or m.channel_id != cid or m.log_time != t:
                        raise McapError(f"{self.path}: message index entry (channel {cid}, t {t}, offset {off}) "
                                        f"of the chunk at {ci.chunk_start_offset} points at no such message")
        if self.statistics is not None:
            s = self.statistics
            if s.message_count != count:
                raise McapError(f"{self.path}: statistics count {s.message_count} messages, the file has {count}")
            if s.channel_message_counts and s.channel_message_counts != {k: v for k, v in counts.items()}:
                raise McapError(f"{self.path}: statistics' per-channel message counts do not match the file")
            if chunks and s.chunk_count != len(chunks):
                raise McapError(f"{self.path}: statistics count {s.chunk_count} chunks, the file has {len(chunks)}")
        return count


def main(argv=None):
    """mcapread.py FILE: checks the file (verify) and prints its channels and counts as JSON."""
    import json
    import sys
    args = sys.argv[1:] if argv is None else argv
    if len(args) != 1:
        sys.stderr.write("usage: mcapread.py FILE.mcap\n")
        return 2
    try:
        r = McapReader(args[0])
        n = r.verify()
    except (OSError, McapError) as e:
        sys.stderr.write(f"mcapread: error: {e}\n")
        return 1
    counts = r.statistics.channel_message_counts if r.statistics else {}
    print(json.dumps({"profile": r.header.profile, "library": r.header.library, "messages": n,
                      "recovered": r.recovered,
                      "chunks": len(r.chunk_indexes), "metadata": r.metadata(),
                      "channels": [{"topic": c.topic, "schema": r.schemas[c.schema_id].name if c.schema_id else "",
                                    "encoding": c.message_encoding, "messages": counts.get(c.id)}
                                   for c in sorted(r.channels.values(), key=lambda c: c.id)]}, indent=1))
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
