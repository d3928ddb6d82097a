# The documentation site: Sphinx builds docs/ with warnings as errors (the Markdown pages, the API
# pages from the numpydoc docstrings, whose Returns/Examples sections docs/conf.py requires, and the
# examples gallery, executed), and the Examples in the public docstrings run as doctests.
import doctest
import importlib
import inspect

import pytest

pytest.importorskip("sphinx", reason="the docs tools are installed by scripts/setup.sh")
pytest.importorskip("numpydoc")
pytest.importorskip("sphinx_gallery")
pytest.importorskip("myst_parser")

from docs_build import ROOT, build_docs  # noqa: E402


def test_docs_build_without_warnings(tmp_path_factory):
    rc, output, html = build_docs(tmp_path_factory)
    assert rc == 0, output[-8000:]
    # The pages exist: narrative (Markdown), API (one per public object), the executed gallery.
    for page in ["index.html", "model.html", "units.html", "api/index.html",
                 "api/generated/gearcore.simulate.html", "api/generated/gearcore.GearSystem.html",
                 "auto_examples/index.html", "auto_examples/03_speed_sweep.html"]:
        assert (html / page).is_file(), page
    api = (html / "api/generated/gearcore.simulate.html").read_text()
    assert "Returns" in api and "Examples" in api
    # The gallery ran the script: its printed output and its figure are on the page.
    sweep = (html / "auto_examples/03_speed_sweep.html").read_text()
    assert "largest Lyapunov exponent" in sweep
    assert list((html / "_images").glob("sphx_glr_03_speed_sweep_*.png"))


def test_api_md_generator_is_gone():
    assert not (ROOT / "scripts/api_docs.py").exists()
    assert not (ROOT / "docs/api.md").exists()


def _documented_objects():
    """(name, object) of every object on the API pages (docs/api/*.rst autosummary entries)."""
    out = []
    for rst in sorted((ROOT / "docs/api").glob("*.rst")):
        lines = rst.read_text().splitlines()
        in_summary = False
        for line in lines:
            if line.startswith(".. autosummary::"):
                in_summary = True
            elif in_summary and line.strip() and not line.startswith(" "):
                in_summary = False
            elif in_summary and line.strip() and not line.strip().startswith(":"):
                name = "gearcore." + line.strip()
                mod, _, attr = name.rpartition(".")
                out.append((name, getattr(importlib.import_module(mod), attr)))
    return out


def _doctests():
    finder = doctest.DocTestFinder(recurse=False)
    tests = []
    for name, obj in _documented_objects():
        members = [(name, obj)]
        if inspect.isclass(obj):
            # Its own members and those of gearcore's own bases (the result mixin's to_xarray).
            own = {}
            for base in reversed(obj.__mro__):
                if base is obj or base.__module__.startswith("gearcore."):
                    own.update(vars(base))
            members += [(f"{name}.{m}", v) for m, v in own.items()
                        if not m.startswith("_") and (inspect.isfunction(v) or isinstance(v, (property, classmethod, staticmethod)))]
        for mname, m in members:
            target = getattr(m, "__func__", None) or getattr(m, "fget", None) or m
            module = importlib.import_module(getattr(target, "__module__", None) or "gearcore")
            for t in finder.find(target, mname, globs=dict(vars(module))):
                if t.examples:
                    tests.append(t)
    return tests


DOCTESTS = _doctests()


@pytest.mark.parametrize("test", DOCTESTS, ids=[t.name for t in DOCTESTS])
def test_docstring_examples_run(test, tmp_path, monkeypatch):
    monkeypatch.chdir(tmp_path)                 # examples that write files write them here
    runner = doctest.DocTestRunner(optionflags=doctest.ELLIPSIS | doctest.NORMALIZE_WHITESPACE)
    out = []
    result = runner.run(test, out=out.append)
    assert result.failed == 0, "".join(out)


def test_every_documented_object_has_examples():
    # The doctests above run only where there are examples; docs/conf.py makes a missing section a
    # build error, this says the same thing in one line per object.
    named = {t.name for t in DOCTESTS}
    # Exceptions are raised, not called: their docstrings say when (gearcore.SolverError, from C++).
    missing = [n for n, o in _documented_objects() if n not in named
               and not (inspect.isclass(o) and issubclass(o, BaseException))]
    assert not missing, missing
