"""What a newcomer installs is what is tested: the installed package carries every file it
reads at run time (found with importlib.resources, never next to the checkout), the proofs
ship as delaystab.proofs and run from it, the command line starts without the heavy
libraries, no submodule import replaces a public function, and the public wrappers have the
real parameters of what they call."""

import importlib
import importlib.resources
import inspect
import json
import subprocess
import sys

import pytest
import yaml

import delaystab
import delaystab.proofs
from conftest import EXAMPLES, FROM_SOURCE, PACKAGE, ROOT


def _python(code: str) -> str:
    """Run ``code`` in a fresh interpreter outside the checkout (-P: the working directory is
    not on sys.path) and return its standard output."""
    run = subprocess.run([sys.executable, "-P", "-c", code], capture_output=True, text=True,
                         timeout=300, cwd="/")
    assert run.returncode == 0, run.stderr
    return run.stdout


def test_the_installed_package_is_tested():
    if FROM_SOURCE:
        pytest.skip("DELAYSTAB_TEST_SOURCE=1: testing the source tree on purpose")
    assert not PACKAGE.is_relative_to(ROOT / "delaystab")
    assert "site-packages" in PACKAGE.parts or "dist-packages" in PACKAGE.parts


def test_run_time_files_ship_inside_the_package():
    files = importlib.resources.files("delaystab")
    assert (files / "reporting" / "templates" / "report.html.j2").is_file()
    proofs = importlib.resources.files("delaystab.proofs")
    for name in (*delaystab.proofs.MODULES, "__init__", "_networks", "_integrate"):
        assert (proofs / f"{name}.py").is_file(), name


def test_the_proofs_load_from_the_package():
    for name in delaystab.proofs.MODULES:
        module = delaystab.proofs.load(name)
        assert module.__name__ == f"delaystab.proofs.{name}"
        assert module.__file__.startswith(str(PACKAGE))
        assert callable(module.prove)


def test_no_module_reads_the_checkout():
    """Nothing in the package finds a file next to its own source (the checkout's examples/,
    templates): such a path does not exist in an installed package. The one use of
    ``__file__`` left is the compiled loops' cache folder (delaystab/sim/compiled.py)."""
    offenders = []
    for path in sorted(PACKAGE.rglob("*.py")):
        text = path.read_text(encoding="utf-8")
        code = [line for line in text.splitlines() if not line.lstrip().startswith("#")]
        for k, line in enumerate(code):
            if ("__file__" in line and path.name != "compiled.py") or '"examples"' in line:
                offenders.append(f"{path.relative_to(PACKAGE)}: {line.strip()}")
    assert not offenders, offenders


def test_the_proofs_copy_of_the_seed_example_is_the_file():
    from delaystab.proofs import _networks

    data = yaml.safe_load((EXAMPLES / "paper_three_arms.yaml").read_text(encoding="utf-8"))
    data.pop("disturbances")
    assert _networks.seed_example() == data


def test_the_command_line_starts_without_the_heavy_libraries():
    heavy = ["control", "matplotlib", "cvxpy", "numba"]
    code = ("import sys, json, delaystab, delaystab.cli\n"
            "delaystab.cli.build_parser()\n"
            f"print(json.dumps([m for m in {heavy!r} if m in sys.modules]))")
    assert json.loads(_python(code)) == []


PUBLIC_FUNCTIONS = ("exact", "certify", "verify", "simulate", "validate", "design", "sweep",
                    "report", "derive", "load", "loads", "with_values")


def test_no_submodule_shadows_a_public_name():
    """Import every submodule (in a fresh interpreter, so no import order hides it), then the
    public functions must still be functions, and no package's public name a module."""
    code = f"""
import importlib, inspect, json, pkgutil, types
import delaystab
names = [m.name for m in pkgutil.walk_packages(delaystab.__path__, "delaystab.")
         if not m.name.endswith("__main__")]           # that one runs the command line
for name in names:
    importlib.import_module(name)
bad = [n for n in {PUBLIC_FUNCTIONS!r} if not inspect.isfunction(getattr(delaystab, n))]
for name in ["delaystab"] + names:
    module = importlib.import_module(name)
    bad += [f"{{name}}.{{n}}" for n in getattr(module, "__all__", ())
            if isinstance(getattr(module, n, None), types.ModuleType)]
print(json.dumps({{"modules": len(names), "bad": bad}}))
"""
    out = json.loads(_python(code))
    assert out["modules"] > 40 and out["bad"] == []


def _implementations():
    from delaystab.exact_analysis import analysis as exact_analysis
    from delaystab import gain_design, reporting, sweeps
    from delaystab.certificates import bundle
    from delaystab.validation import agreement as validation
    from delaystab.lmi import table

    return {"exact": exact_analysis.exact, "certify": table.certify, "verify": bundle.verify,
            "simulate": importlib.import_module("delaystab.sim.simulate").simulate,
            "validate": validation.validate, "design": gain_design.design,
            "sweep": sweeps.sweep, "report": reporting.report}


#: keyword parameters a wrapper adds by composing another stage (exact's ``prove``: the
#: crossing-set proof of `delaystab.lmi.crossing_set.with_proof`, a layer above the analysis;
#: certify's request resolved by `delaystab.lmi.certify`)
COMPOSED = {"exact": [("prove", inspect.Parameter.KEYWORD_ONLY, False)],
            # certify's request (`delaystab.lmi.request`): one criterion, the file's values
            "certify": [(name, inspect.Parameter.KEYWORD_ONLY, None)
                        for name in ("method", "order", "values")]}


@pytest.mark.parametrize("name", ["exact", "certify", "verify", "simulate", "validate",
                                  "design", "sweep", "report"])
def test_the_wrappers_have_the_real_parameters(name):
    """delaystab.exact/certify/verify/simulate/validate/design/sweep/report import cvxpy,
    numba, Dask or matplotlib on first use, but show (and take) exactly the keyword
    parameters and defaults of the function they call, each described in the docstring."""
    wrapper, real = getattr(delaystab, name), _implementations()[name]

    def params(f):
        return [(p.name, p.kind, p.default) for p in inspect.signature(f).parameters.values()]

    assert params(wrapper) == params(real) + COMPOSED.get(name, [])
    doc = inspect.getdoc(wrapper)
    assert "Returns" in doc
    for p in list(inspect.signature(real).parameters)[1:]:
        assert p in doc, f"delaystab.{name}'s docstring does not describe {p!r}"


def test_help_shows_the_parameters():
    text = subprocess.run([sys.executable, "-P", "-c", "import delaystab; help(delaystab.exact)"],
                          capture_output=True, text=True, timeout=120,
                          env={"PAGER": "cat", "PATH": "/usr/bin:/bin",
                               **({"PYTHONPATH": str(ROOT)} if FROM_SOURCE else {})}).stdout
    assert "tau_max=None" in text and "pade=False" in text and "**options" not in text


def test_a_wheel_build_leaves_the_checkout_as_it_was(tmp_path):
    """pip wheel . (what the README's commands run) builds out of tree: setuptools' build/
    and delaystab.egg-info/ go to a temporary directory (build_backend/out_of_tree.py), so
    the source tree holds the same files afterwards; the wheel has the package's data."""
    import shutil
    import zipfile
    src = tmp_path / "src"
    src.mkdir()
    for name in ("pyproject.toml", "README.md", "MANIFEST.in"):
        shutil.copy2(ROOT / name, src / name)
    ignore = shutil.ignore_patterns("__pycache__", "*.pyc")
    for name in ("build_backend", "delaystab", "proofs"):
        shutil.copytree(ROOT / name, src / name, symlinks=True, ignore=ignore)

    def tree():
        return sorted(str(p.relative_to(src)) for p in src.rglob("*"))
    before = tree()
    run = subprocess.run([sys.executable, "-m", "pip", "wheel", "--no-deps", "-q", "-w",
                          str(tmp_path / "dist"), str(src)], capture_output=True, text=True,
                         timeout=600)
    assert run.returncode == 0, run.stderr
    assert tree() == before
    assert not (src / "build").exists() and not list(src.glob("*.egg-info"))
    wheel, = (tmp_path / "dist").glob("delaystab-*.whl")
    names = zipfile.ZipFile(wheel).namelist()
    assert "delaystab/reporting/templates/report.html.j2" in names
    assert "delaystab/proofs/_networks.py" in names
    assert not any(n.startswith("build_backend") for n in names)
