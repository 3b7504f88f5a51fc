"""The Python API: the same derivation as the command line (its JSON, text and reports compared), values
read by the file's reader (the CLI's bad-input cases raise the same messages), task functions made from
the registry, frozen derivations, compiled closed forms against a numpy forward kinematics."""
from __future__ import annotations

import inspect
import json
import random
import subprocess
import sys

import numpy as np
import pytest
import yaml
from typer.testing import CliRunner

import kinsolve as ks
from kinsolve.cli.commands import app
from kinsolve.errors import InputError, KinsolveError
from kinsolve.tasks import TASKS
from tests import test_cli, test_cli_conventions, test_messages
from tests.conftest import ROOT, float_rows, numeric_jacobian, random_rows, robot_from

P01 = ROOT / "problems" / "p01.yaml"
# sheet 03, problem 1: tau = (18.7071, 12.7071, 16.4853, 8), as the tutorial's solution gives them
SHEET_TAU = [18.7071, 12.7071, 16.4853, 8.0]


def cli(*args: str, env: dict | None = None):
    return CliRunner().invoke(app, [str(a) for a in args], env=env)


def cli_json(*args: str):
    result = cli(*args, "--json")
    assert result.exit_code in (0, 1), result.output
    return json.loads(result.output)


def p01_fields() -> dict:
    """p01.yaml's fields as Python values (what a user would type)."""
    return yaml.safe_load(P01.read_text(encoding="utf-8"))


# --- one derivation, two faces ------------------------------------------------------------------

def test_the_loaded_problem_gives_the_sheets_torques():
    d = ks.load(P01).solve()
    tau = d.result.tau
    assert tau.shape == (4, 1) and tau.free_symbols        # symbolic, in the joint variables
    values = d.problem.values
    assert np.allclose([float(e.subs(values)) for e in tau], SHEET_TAU, atol=1e-4)
    assert np.allclose(d.step("tau").value.ravel(), SHEET_TAU, atol=1e-4)
    assert d.passed and all(c.passed for c in d.checks)


def test_load_gives_the_clis_json_and_the_task_function_with_the_same_givens_too():
    expected = cli_json("statics", P01)
    assert json.loads(ks.load(P01).solve().to_json()) == expected
    fields = p01_fields()
    robot = ks.robot(fields.pop("robot"))
    assert fields.pop("task") == "statics"
    assert json.loads(ks.statics(robot, **fields).to_json()) == expected
    assert json.loads(ks.statics("tum_4r", **fields).to_json()) == expected     # the robot by name


def test_values_in_python_forms_are_read_as_the_files():
    import sympy
    robot = ks.robot("tum_4r")
    d = ks.statics(robot, configuration=[0, sympy.pi / 2, -sympy.pi / 2, np.int64(0)],
                   wrench={"frame": 4, "force": np.array([0, 6, 0]), "moment": (7, 0, 8)},
                   tool={"frame": 4, "position": sympy.Matrix([0, 0, 9])})
    assert np.allclose(d.step("tau").value.ravel(), SHEET_TAU, atol=1e-4)


def test_at_derives_again_like_set_and_leaves_the_derivation_as_it_was():
    d = ks.load(P01).solve()
    before = d.to_json()
    changed = d.at(theta2="30 deg")
    assert json.loads(changed.to_json()) == cli_json("statics", P01, "--set", "theta2=30 deg")
    assert d.to_json() == before and changed is not d
    assert json.loads(changed.at(theta3="0 deg").to_json()) == \
        cli_json("statics", P01, "--set", "theta2=30 deg", "--set", "theta3=0 deg")


def test_derive_is_the_task_commands_path_with_its_options():
    path = ROOT / "problems" / "p02.yaml"
    d = ks.derive(path, "jacobian", frame=0, method="geometric")
    assert json.loads(d.to_json()) == cli_json("jacobian", path, "--frame", "0", "--method", "geometric")


def test_text_is_the_terminal_rendering_at_its_width():
    for width in (60, 80):
        out = cli("statics", P01, "--no-color", env={"COLUMNS": str(width)}).output
        assert ks.load(P01).solve().to_text(width) == out


def test_markdown_and_html_are_the_reports():
    d = ks.load(P01).solve()
    assert d.to_markdown() == cli("report", P01, "--stdout").output
    assert d.to_markdown(audience="key") == cli("report", P01, "--stdout", "--audience", "key").output
    assert d.to_html(pictures=False) == cli("report", P01, "--stdout", "--format", "html").output


def test_a_sheet_is_its_parts_each_as_solve_derives_it():
    path = ROOT / "problems" / "sheet05.yaml"
    sheet = ks.load(path)
    assert isinstance(sheet, ks.Sheet) and len(sheet) > 1
    parts = cli_json("solve", path)
    for d, part in zip(sheet.solve(), parts, strict=True):
        assert d.as_dict() == {k: v for k, v in part.items() if k not in ("file", "part")}


def test_steps_by_name_and_the_result_fields():
    d = ks.load(P01).solve()
    assert list(d.steps)[:4] == ["f_4", "n_4", "f_3", "n_3"]
    n1 = d.steps["n_1"]
    assert n1.label == "¹n₁" and n1.expression.shape == (3, 1) and n1.value.shape == (3, 1)
    assert n1.formula and "n_{1}" in n1.latex
    assert d.step("¹n₁").name == "n_1" and d.step("τ").name == "tau"
    with pytest.raises(KeyError, match="unknown step 'n1_'.*Known steps: f_4, n_4"):
        d.steps["n1_"]
    with pytest.raises(AttributeError, match="has no field 'taus'"):
        d.result.taus


# --- bad input: the command line's cases, the same messages -------------------------------------

def _cli_message(*args) -> str:
    """The message the command line prints for bad input (exit status 2)."""
    result = cli(*args)
    assert result.exit_code == 2, result.output
    return result.output.strip().removeprefix("error: ")


def _api_error(call) -> KinsolveError:
    with pytest.raises(KinsolveError) as caught:
        call()
    return caught.value


@pytest.mark.parametrize("case", sorted(test_cli.BAD_PROBLEMS))
def test_the_clis_bad_problem_files_raise_the_same_message(tmp_path, case):
    text, _ = test_cli.BAD_PROBLEMS[case]
    path = test_cli._write(tmp_path, text)
    error = _api_error(lambda: ks.load(path).solve())
    assert error.message() == _cli_message("statics", path)


@pytest.mark.parametrize("case", sorted(test_messages.CASES))
def test_the_clis_message_cases_raise_the_same_message(tmp_path, case):
    text, command, _ = test_messages.CASES[case]
    path = tmp_path / "p.yaml"
    path.write_text(text, encoding="utf-8")
    error = _api_error(lambda: ks.derive(path, command))
    assert error.message() == _cli_message(command, path)


def _as_fields(text: str):
    """A problem file's text as keyword arguments (None where YAML itself refuses it)."""
    try:
        data = yaml.safe_load(text)
    except yaml.YAMLError:
        return None
    return data if isinstance(data, dict) and "task" in data else None


@pytest.mark.parametrize("case", sorted(test_cli.BAD_PROBLEMS))
def test_the_same_values_as_keyword_arguments_get_the_files_words(tmp_path, case):
    """The file's message, for the field and what to do, with the source named <python> (no line)."""
    text, _ = test_cli.BAD_PROBLEMS[case]
    fields = _as_fields(text)
    if fields is None or case == "duplicate key":
        pytest.skip("not a mapping of fields in Python")
    path = test_cli._write(tmp_path, text)
    from_file = _api_error(lambda: ks.load(path).solve())
    robot, task = fields.pop("robot", None), fields.pop("task")
    function = getattr(ks, task, None)
    if function is None:
        with pytest.raises(AttributeError):
            getattr(ks, task)
        return
    from_call = _api_error(lambda: function(robot, **fields))
    assert isinstance(from_call, InputError) and from_call.file == "<python>" and from_call.line is None
    assert (from_call.field, from_call.what.split(" (searched")[0]) == \
        (from_file.field, from_file.what.split(" (searched")[0])


@pytest.mark.parametrize("case", sorted(test_cli.BAD_ROBOTS))
def test_the_clis_bad_robots_built_in_python_get_the_same_words(tmp_path, case):
    robots, _ = test_cli.BAD_ROBOTS[case]
    path = test_cli._write(tmp_path, (ROOT / "problems/planar_2r_statics.yaml").read_text(), robots)
    from_file = _api_error(lambda: ks.load(path).solve())
    entry = yaml.safe_load(robots)["planar_2r"]
    from_dict = _api_error(lambda: ks.robot_from_dict(entry, "planar_2r"))
    assert from_dict.file == "<python>"
    assert (from_dict.field.removeprefix("planar_2r."), from_dict.what) == \
        (from_file.field.removeprefix("planar_2r."), from_file.what)


@pytest.mark.parametrize("setting", [s for s, _ in test_cli_conventions.BAD_SETTINGS if "=" in s])
def test_the_clis_bad_settings_raise_the_same_message_through_at(setting):
    name, _, value = setting.partition("=")
    error = _api_error(lambda: ks.load(P01).solve().at(**{name: value}))
    assert error.message() == _cli_message("statics", P01, "--set", setting)


def test_an_unknown_keyword_gets_a_did_you_mean_and_nothing_is_printed(capsys):
    error = _api_error(lambda: ks.statics("tum_4r", wrnech={}))
    assert error.message().startswith("<python>: wrnech: unknown field 'wrnech'; did you mean 'wrench'?")
    error = _api_error(lambda: ks.statics("tum_4r", wrench={"frame": 4, "force": [0, 6], "moment": [0, 0, 0]}))
    assert error.message() == "<python>: wrench.force: expected a vector of 3 entries, got shape 2x1"
    error = _api_error(lambda: ks.statics("tum_4r", wrench={"frame": 4, "force": [0, "6 +* 2", 0],
                                                            "moment": [0, 0, 0]}))
    assert error.message().startswith("<python>: wrench.force[2]: ")
    assert _api_error(lambda: ks.robot("pum560")).message().startswith(
        "<python>: robot: unknown robot 'pum560'; did you mean 'puma560'?")
    assert capsys.readouterr() == ("", "")


# --- the task functions, made from the registry ----------------------------------------------------

def test_every_task_has_its_function_with_its_fields_in_signature_and_docstring():
    assert set(TASKS) <= set(ks.__all__) and set(TASKS) <= set(ks.api.__all__)
    for name, spec in TASKS.items():
        function = getattr(ks, name)
        parameters = inspect.signature(function).parameters
        assert list(parameters)[0] == "robot"
        for field in spec.fields:
            assert field in parameters and field in function.__doc__
            required = field in spec.required
            assert (parameters[field].default is inspect.Parameter.empty) == required
        assert "configuration" in parameters and "expected" in parameters


def test_every_name_of_all_resolves():
    for name in ks.__all__:
        assert getattr(ks, name) is not None


def test_import_kinsolve_loads_neither_sympy_nor_numpy():
    code = "import sys, kinsolve; print(sorted(m for m in ('sympy', 'numpy') if m in sys.modules))"
    out = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True, timeout=60)
    assert out.stdout.strip() == "[]", out.stderr


def test_a_time_limit_stops_a_solve_with_the_commands_error():
    from kinsolve.errors import TimeLimitError
    with pytest.raises(TimeLimitError, match="stopped after 0.01 s"):
        ks.load(ROOT / "problems" / "robots" / "panda_jacobian.yaml").solve(timeout=0.01)


def test_a_derivation_is_frozen():
    import dataclasses
    d = ks.load(P01).solve()
    with pytest.raises(dataclasses.FrozenInstanceError):
        d.solution = None


# --- compiled closed forms against a numpy forward kinematics -------------------------------------

@pytest.mark.parametrize("seed", range(3))
def test_a_compiled_jacobian_matches_finite_differences_of_numpy_fk_on_a_batch(seed):
    rng = random.Random(seed)
    rows = random_rows(rng, 3)
    convention = rng.choice(["standard", "modified"])
    robot = robot_from(rows, convention)
    d = ks.jacobian(robot, frame=0, method="geometric")
    J = d.result.compile("J")
    Q = np.random.default_rng(seed).uniform(-np.pi, np.pi, (7, 3))
    batch = J(Q)
    assert batch.shape == (7, 6, 3)
    for q, got in zip(Q, batch):
        assert np.allclose(got, numeric_jacobian(float_rows(rows), convention, q), atol=1e-6)
    assert np.allclose(J(Q[0]), batch[0])                     # one configuration: one matrix
    assert np.allclose(ks.compile("J", d)(Q), batch)


def test_compiled_with_the_parameters_as_arguments():
    arm = ks.robot("planar_2r")
    d = ks.jacobian(arm, frame=0, method="geometric", parameters={"a1": 0.5, "a2": 0.3})
    J = ks.compile(d.result.J, arm, parameters=True)
    assert J.parameters == ("a1", "a2")
    Q = np.random.default_rng(1).uniform(-np.pi, np.pi, (5, 2))
    for a1, a2 in ((0.5, 0.3), (1.0, 2.0)):
        rows = [("revolute", 0.0, 0.0, a1, 0.0), ("revolute", 0.0, 0.0, a2, 0.0)]
        got = J(Q, a1=a1, a2=a2)
        for q, J_q in zip(Q, got):
            assert np.allclose(J_q, numeric_jacobian(rows, "standard", q), atol=1e-6)
    with pytest.raises(KinsolveError, match="no values for a1, a2"):
        ks.compile(d.result.J, arm)            # the library's planar_2r has no numbers for its lengths


# --- notebook display ----------------------------------------------------------------------------

def test_a_derivation_shows_its_results_with_mathml_and_folds_its_steps():
    html = ks.load(P01).solve()._repr_html_()
    assert "<math" in html and "<details>" in html and "<svg" in html
    for number in ("18.7071", "12.7071", "16.4853"):
        assert number in html
    head = html.split("<details>")[0]
    assert "Solution step by step" not in head and "Solution step by step" in html


def test_what_a_user_names_reaches_the_page_escaped():
    fields = p01_fields()
    del fields["robot"], fields["task"]
    fields["title"] = "<script>alert(1)</script> & co"
    d = ks.statics("tum_4r", **fields)
    html, markdown = d._repr_html_(), d._repr_markdown_()
    assert "<script>" not in html and "&lt;script&gt;" in html
    assert "<script>" not in markdown


def test_a_problem_built_in_python_has_a_title_and_no_file_to_link():
    d = ks.statics("planar_2r", parameters={"a1": 1, "a2": 1}, configuration=[0, "90 deg"],
                   wrench={"frame": 2, "force": [1, 0, 0], "moment": [0, 0, 0]})
    markdown = d.to_markdown()
    assert markdown.splitlines()[1] == "# statics · planar\\_2r"
    assert "Problem file" not in markdown and "<python>" not in markdown and "&lt;python&gt;" not in markdown
    assert d.as_dict()["robot_from"]["kind"] == "bundled"
    assert "robot two_link built in Python" in ks.statics(
        ks.robot_from_dict({"convention": "standard", "links": [
            {"joint": "revolute", "theta": "theta1", "d": 0, "a": 1, "alpha": 0}]}, "two_link"),
        wrench={"frame": 1, "force": [0, 1, 0], "moment": [0, 0, 0]}).to_text()


def test_a_robot_a_step_and_a_result_show_themselves():
    arm = ks.robot("puma560")
    assert "<table>" in arm._repr_html_() and "<math" in arm._repr_html_() and "| $i$ |" in arm._repr_markdown_()
    d = ks.load(P01).solve()
    assert d.steps["n_1"]._repr_latex_().startswith("$$") and "<math" in d.steps["n_1"]._repr_html_()
    assert "<math" in d.result._repr_html_() and "18.7071" in d.result._repr_html_()
