"""The independent Python decoder against the wire test vectors of fmu-spec/wire/."""

import json
import struct
from pathlib import Path

import pytest

import wire_decoder as wd

SPEC = Path(__file__).resolve().parents[2] / "fmu-spec" / "wire"
VECTORS = json.loads((SPEC / "vectors.json").read_text())
INVALID = json.loads((SPEC / "invalid.json").read_text())
ERRORS = {"malformed": wd.Malformed, "version_mismatch": wd.VersionMismatch, "trailing": wd.Trailing}


def same(a, b, path="value"):
    """Deep equality that also insists on the same types (True is not 1, 1 is not 1.0)."""
    assert type(a) is type(b), f"{path}: {a!r} ({type(a).__name__}) vs {b!r} ({type(b).__name__})"
    if isinstance(a, dict):
        assert a.keys() == b.keys(), f"{path}: keys {sorted(a)} vs {sorted(b)}"
        for k in a:
            same(a[k], b[k], f"{path}.{k}")
    elif isinstance(a, list):
        assert len(a) == len(b), f"{path}: {len(a)} vs {len(b)} elements"
        for i, (x, y) in enumerate(zip(a, b)):
            same(x, y, f"{path}[{i}]")
    else:
        assert a == b, f"{path}: {a!r} vs {b!r}"


def by_name(name):
    return next(v for v in VECTORS if v["name"] == name)


def bytes_of(name):
    return bytes.fromhex(by_name(name)["hex"])


@pytest.mark.parametrize("vector", VECTORS, ids=[v["name"] for v in VECTORS])
def test_vector_decodes_to_its_json_value(vector):
    decoded = wd.decode(bytes.fromhex(vector["hex"]), vector["kind"])
    same(decoded, vector["value"])


def test_vectors_cover_every_variant():
    seen = {"request": set(), "reply": set()}
    for v in VECTORS:
        body = v["value"]["body"]
        seen[v["kind"]].add(body if isinstance(body, str) else next(iter(body)))
    for kind, schema in wd.BODIES.items():
        assert seen[kind] == {name for name, _ in schema[2]}, kind


@pytest.mark.parametrize("vector", INVALID, ids=[v["name"] for v in INVALID])
def test_invalid_vector_is_refused_with_its_class(vector):
    with pytest.raises(ERRORS[vector["error"]]):
        wd.decode(bytes.fromhex(vector["hex"]), vector["kind"])


def test_every_truncation_is_malformed():
    for name in ("request_step", "reply_hello", "reply_values"):
        data = bytes_of(name)
        kind = by_name(name)["kind"]
        for n in range(len(data)):
            with pytest.raises(wd.Malformed, match=r"malformed|shorter|truncated"):
                wd.decode(data[:n], kind)


def test_trailing_bytes_are_refused_and_counted():
    data = bytes_of("request_terminate") + b"\x00\x00"
    with pytest.raises(wd.Trailing, match="after 16 of 18 bytes: 2 trailing bytes"):
        wd.decode(data, "request")


def test_bad_tags_name_the_type():
    data = bytearray(bytes_of("request_describe"))
    data[12:16] = struct.pack("<I", 12)
    with pytest.raises(wd.Malformed, match="tag 12 is not a variant of Request"):
        wd.decode(data, "request")
    data = bytearray(bytes_of("reply_error_fatal"))
    data[16:20] = struct.pack("<I", 9)
    with pytest.raises(wd.Malformed, match="tag 9 is not a variant of Status"):
        wd.decode(data, "reply")


def test_bad_bool_option_and_utf8_bytes():
    data = bytearray(bytes_of("request_enter_initialization_open"))
    data[26] = 2
    with pytest.raises(wd.Malformed, match="bool byte 0x02"):
        wd.decode(data, "request")
    data = bytearray(bytes_of("request_enter_initialization_open"))
    data[24] = 7
    with pytest.raises(wd.Malformed, match="Option tag 7"):
        wd.decode(data, "request")
    data = bytearray(bytes_of("request_hello"))
    data[28] = 0xFF
    with pytest.raises(wd.Malformed, match="not UTF-8"):
        wd.decode(data, "request")


def test_version_mismatch_names_both_versions_and_reads_nothing_else():
    data = struct.pack("<I", 3) + b"\xff"  # garbage after the version is never looked at
    with pytest.raises(wd.VersionMismatch, match="we speak version 2, the peer sent version 3") as e:
        wd.decode(data, "reply")
    assert (e.value.ours, e.value.theirs) == (2, 3)


def test_hostile_length_prefix_is_refused_without_allocating():
    data = bytearray(bytes_of("request_deserialize_state"))
    data[20:28] = struct.pack("<Q", 2**63)
    with pytest.raises(wd.Malformed, match="claims 9223372036854775808 elements"):
        wd.decode(data, "request")


def test_over_limit_message_is_too_large():
    data = bytes_of("reply_ok") + bytes(wd.MAX_MESSAGE_LEN)
    with pytest.raises(wd.TooLarge):
        wd.decode(data, "reply")


def test_header_sits_at_fixed_offsets():
    assert wd.peek_header(bytes_of("request_terminate")) == (wd.PROTOCOL_VERSION, 2**64 - 1)
    assert wd.peek_header(b"\x01\x00\x00") is None


def test_decoded_request_reads_as_the_spec_says():
    """One vector spelled out field by field, as in the worked example of wire.md."""
    value = wd.decode(bytes_of("request_step"), "request")
    step = value["body"]["Step"]
    assert step["t_ns"] == 1_000_000 and step["dt_ns"] == 1_000_000
    assert step["inputs"]["refs"]["f64"] == [0] and step["inputs"]["values"]["f64"] == [2.5]
    assert step["outputs"]["bool"] == [3]


CORPUS = json.loads((SPEC / "corpus.json").read_text())
CLASSES = {wd.Malformed: "malformed", wd.VersionMismatch: "version_mismatch", wd.Trailing: "trailing",
           wd.TooLarge: "too_large"}


def test_fuzz_corpus_is_classified_as_the_rust_decoder_does():
    """Differential check: every input the fuzzer kept, accepted or refused alike by both
    decoders, with the same value where JSON can hold it."""
    assert len(CORPUS) > 100
    compared = 0
    for entry in CORPUS:
        data = bytes.fromhex(entry["hex"])
        for kind in ("request", "reply"):
            expected = entry[kind]
            try:
                value = wd.decode(data, kind)
            except wd.WireError as e:
                assert CLASSES[type(e)] == expected["class"], f"{kind} {entry['hex']}: {e}"
                continue
            assert expected["class"] == "ok", f"{kind} {entry['hex']}: decoded, Rust says {expected['class']}"
            if "value" in expected:
                same(value, expected["value"])
                compared += 1
    assert compared > 20
