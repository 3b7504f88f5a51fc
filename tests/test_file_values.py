"""What a YAML or JSON file may hold: JSON's kinds of value only, and no integer too long to convert.

Every file kinsolve reads -- submissions, problems, robots, sheets -- refuses a YAML tag beyond
text, numbers, true/false, null, lists and mappings with a message that names the file, the
line and the field. An integer of more than 60 digits, in any base, is never converted: in a
file the user named it is an error, in a submission only the answer that holds it cannot be
read, and the message says how long it is instead of showing it.
"""
from __future__ import annotations

import json
from functools import lru_cache

import pytest
from typer.testing import CliRunner

from kinsolve.cli.commands import app
from kinsolve.errors import InputError
from kinsolve.grading.grade import grade_submission
from kinsolve.grading.key import prepare
from kinsolve.grading.sheet import load_sheet
from kinsolve.grading.submission import parse_submission
from kinsolve.io.yamlsource import LongInteger, loads
from tests.conftest import ROOT

TAGGED = {                                    # a value of each kind beyond JSON's, as a submission might hold it
    "set": ("!!set {a, b, c}", "tag '!!set' is not supported"),
    "omap": ("!!omap [{a: 1}, {b: 2}]", "tag '!!omap' is not supported"),
    "pairs": ("!!pairs [{a: 1}, {a: 2}]", "tag '!!pairs' is not supported"),
    "binary": ("!!binary aGVsbG8=", "tag '!!binary' is not supported"),
    "timestamp": ("!!timestamp 2024-01-01", "a date or time"),
    "date": ("2024-05-17", "a date or time"),
    "time": ("2024-05-17 10:30:00", "a date or time"),
    "own tag": ("!vector [1, 2, 3]", "tag '!vector' is not supported"),
    "python": ("!!python/tuple [1, 2]", "tag '!!python/tuple' is not supported"),
}


@lru_cache(maxsize=1)
def key():
    return prepare(load_sheet(ROOT / "sheets" / "sheet03.yaml"))


@pytest.mark.parametrize("kind", sorted(TAGGED))
def test_a_value_beyond_json_is_refused_with_the_line_and_the_field(kind):
    written, fragment = TAGGED[kind]
    for untrusted in (False, True):
        with pytest.raises(InputError) as info:
            loads(f"title: t\nitems:\n  - x: {written}\n", "f.yaml", untrusted=untrusted)
        assert info.value.line == 3 and info.value.field == "items[1].x"
        assert fragment in info.value.message() and "text, numbers, true/false, null, lists and mappings" \
            in info.value.message()


def test_a_merge_key_and_a_tagged_key_are_refused_too():
    with pytest.raises(InputError, match="merge key '<<' is not supported"):
        loads("a:\n  <<: {b: 1}\n", "f.yaml")
    with pytest.raises(InputError, match="tag '!!binary' is not supported"):
        loads("? !!binary aGVsbG8=\n: 1\n", "f.yaml")


def test_explicit_json_kinds_are_read():
    data = loads("a: !!str 0123\nb: !!int '12'\nc: !!float '1.5'\nd: !!bool 'yes'\ne: !!null ''\n"
                 "f: !!seq [1]\ng: !!map {h: 1}\n", "f.yaml").data
    assert data == {"a": "0123", "b": 12, "c": 1.5, "d": True, "e": None, "f": [1], "g": {"h": 1}}


def test_a_submission_with_a_tag_is_refused_whole_and_the_message_is_one_line():
    s = parse_submission("student: s\nanswers:\n  p1:\n    f_3: !!set {a, b, c, d, e, f, g}\n", "s.yaml")
    assert s.error == ("the YAML tag '!!set' is not supported: kinsolve reads only text, numbers, true/false, null, "
                       "lists and mappings; write the value without the tag (line 4)")


def test_an_id_that_yaml_would_read_as_a_date_is_its_text():
    assert parse_submission("student: 2024-01-01\nanswers: {}\n", "s.yaml").student == "2024-01-01"
    assert parse_submission("student: x\nlms_id: 2024-01-01\nanswers: {}\n", "s.yaml").notes[0].kind == \
        "field 'lms_id'"                                           # not digits: ignored, with a note


@pytest.mark.parametrize("file, text, message", [
    ("p.yaml", "title: t\ndescription: 2024-01-01\nrobot: planar_2r\ntask: fk\n", "p.yaml:2: description: a date"),
    ("robots.yaml", "r: !!set {a}\n", "robots.yaml:1: r: the YAML tag '!!set' is not supported"),
    ("sheet.yaml", "title: !!binary aGVsbG8=\nproblems: {}\n", "sheet.yaml:1: title: the YAML tag '!!binary'"),
])
def test_problem_robot_and_sheet_files_refuse_them_too(tmp_path, file, text, message):
    (tmp_path / file).write_text(text)
    if file == "sheet.yaml":
        (tmp_path / "subs").mkdir()
        args = ["grade", str(tmp_path / file), str(tmp_path / "subs")]
    else:
        if file == "robots.yaml":
            (tmp_path / "p.yaml").write_text("title: t\nrobot: planar_2r\ntask: fk\n")
        args = ["fk", str(tmp_path / "p.yaml")]
    result = CliRunner().invoke(app, args)
    assert result.exit_code == 2 and "Traceback" not in result.output
    assert message in " ".join(result.output.split()), result.output


# --- integers too long to convert -------------------------------------------------------------------

LONG = {                                   # literal -> how the message describes it
    "0x" + "f" * 4000: "an integer of 4,002 digits (hexadecimal)",
    "-0x" + "1" * 100: "an integer of 102 digits (hexadecimal)",
    "0b" + "1" * 3000: "an integer of 3,002 digits (binary)",
    "0" + "7" * 200: "an integer of 201 digits (octal)",
    "9" * 5000: "an integer of 5,000 digits",
    "1" * 61: "an integer of 61 digits",
    ":".join(["59"] * 40): "an integer of 119 digits (sexagesimal)",
}


@pytest.mark.parametrize("literal", sorted(LONG, key=len))
def test_a_long_integer_in_a_file_the_user_named_is_an_error_naming_its_length(literal):
    with pytest.raises(InputError) as info:
        loads(f"a:\n  b: [1, {literal}]\n", "f.yaml")
    assert (info.value.line, info.value.field) == (2, "a.b[2]")
    assert info.value.what == f"{LONG[literal]}: numbers of at most 60 digits are read"


@pytest.mark.parametrize("literal", sorted(LONG, key=len))
def test_a_long_integer_in_a_submission_costs_only_its_answer(literal):
    """The other answers are graded; the long one is described, never shown or converted."""
    text = f"student: s\nanswers:\n  p1:\n    tool_moment_z: {literal}\n    tool_force: [0, 6, 0]\n"
    for submission in (parse_submission(text, "s.yaml"), _as_json(literal)):
        items = {i.item: i for i in grade_submission(key(), submission).items}
        assert items["tool_force"].status == "correct"
        moment = items["tool_moment_z"]
        if _decimal(literal) or submission.file.endswith(".yaml"):
            assert (moment.status, moment.code) == ("invalid", "too_large")
            assert moment.detail == f"{LONG[literal]}: numbers of at most 60 digits are read"
            assert literal[-30:] not in moment.given and literal[-30:] not in moment.detail
        else:                              # in JSON a text, which the parser refuses: not a decimal
            assert moment.status == "invalid"


def _decimal(literal: str) -> bool:
    return literal.isdigit() and not literal.startswith("0")


def _as_json(literal: str):
    """The same submission in JSON, where only decimal integers exist (others as text, refused by the parser)."""
    value = literal if _decimal(literal) else json.dumps(literal)
    return parse_submission('{"student": "s", "answers": {"p1": {"tool_moment_z": ' + value
                            + ', "tool_force": [0, 6, 0]}}}', "s.json")


def test_a_long_integer_as_a_key_or_an_id_is_kept_as_its_text():
    hex_key = "0x" + "f" * 1000                          # a plain key: at most 1024 characters in YAML
    s = parse_submission(f"student: s\nanswers:\n  p1:\n    {hex_key}: 1\n    tool_force: [0, 6, 0]\n", "s.yaml")
    assert s.error is None and hex_key in s.answers["p1"]
    r = grade_submission(key(), s)
    assert r.total == 1 and any("unknown item" in n and len(n) < 400 for n in r.notes)
    long_id = parse_submission(f"student: {hex_key}\nanswers: {{}}\n", "s.yaml")
    assert "is not allowed" in long_id.error and len(long_id.error) <= 300


def test_integers_of_up_to_sixty_digits_are_numbers():
    assert loads("a: " + "1" * 60 + "\nb: 0x1F\nc: 1:30\n", "f.yaml").data == {"a": int("1" * 60), "b": 31, "c": 90}
    assert str(LongInteger.of("+" + "1" * 70)) == "an integer of 70 digits"
