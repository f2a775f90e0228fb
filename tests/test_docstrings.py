"""Every public function and class of pretwist's public modules (their __all__) has a docstring
with an Examples section whose doctests `make test` runs (pytest --doctest-modules)."""

from __future__ import annotations

import importlib
import inspect
import pkgutil

import pretwist


def _public_objects():
    for info in pkgutil.walk_packages(pretwist.__path__, "pretwist."):
        short = info.name.removeprefix("pretwist.")
        if any(part.startswith("_") for part in short.split(".")):
            continue
        module = importlib.import_module(info.name)
        for name in getattr(module, "__all__", ()):
            obj = getattr(module, name)
            if (inspect.isfunction(obj) or inspect.isclass(obj)) and obj.__module__ == info.name:
                yield f"{short}.{name}", obj


def test_every_public_function_with_parameters_documents_them_numpydoc_style() -> None:
    """numpydoc: a Parameters section (and Returns where something is returned) before Examples."""
    missing = []
    for name, obj in _public_objects():
        if not inspect.isfunction(obj):
            continue
        doc = inspect.getdoc(obj) or ""
        signature = inspect.signature(obj)
        if signature.parameters and "Parameters\n----------" not in doc:
            missing.append(f"{name} (Parameters)")
        returns = signature.return_annotation not in (None, "None", inspect.Signature.empty)
        if returns and "Returns\n-------" not in doc:
            missing.append(f"{name} (Returns)")
        if "Examples\n--------" not in doc:
            missing.append(f"{name} (Examples)")
    assert not missing, ", ".join(missing)


def test_every_public_function_and_class_has_a_doctest() -> None:
    missing = [name for name, obj in _public_objects() if ">>>" not in (inspect.getdoc(obj) or "")]
    assert not missing, f"no doctest in: {', '.join(missing)}"
    assert len(list(_public_objects())) > 90
