"""No instance of a bound class without its __init__.

pybind11 (2.10) lets ``Cls.__new__(Cls)`` make an instance whose C++ object was never
constructed, and its methods then read whatever the memory holds (a crash, or garbage).
Every class of decant._decant gets a metaclass that marks the class being constructed
through ``Cls(...)`` and a ``__new__`` that refuses to make an instance otherwise, so no
uninitialised instance can exist. Instances pybind11 returns from C++ do not pass through
``__new__``; pickle and copy go through ``__reduce__`` (a constructing function), never
``__new__``.
"""
import threading

_constructing = threading.local()


def _meta_of(base):
    class Constructing(base):
        def __call__(cls, *args, **kwargs):
            previous = getattr(_constructing, "cls", None)
            _constructing.cls = cls
            try:
                return super().__call__(*args, **kwargs)
            finally:
                _constructing.cls = previous

    Constructing.__name__ = Constructing.__qualname__ = base.__name__
    return Constructing


def guard_classes(module):
    """Applies the rule to every pybind11 class of `module` (each once)."""
    metas = {}
    for name in dir(module):
        cls = getattr(module, name)
        if not isinstance(cls, type) or "__new__" in cls.__dict__ and getattr(cls.__new__, "_decant_guard", False):
            continue
        meta = type(cls)
        if meta is type or not meta.__name__.startswith("pybind11"):
            continue  # named tuples, exceptions
        if meta not in metas:
            metas[meta] = _meta_of(meta)
        original = cls.__new__

        def __new__(subclass, *args, _original=original, **kwargs):
            if getattr(_constructing, "cls", None) is not subclass:
                raise TypeError(f"{subclass.__module__}.{subclass.__qualname__}: make one by calling the class "
                                f"(an instance made by __new__ alone has no C++ object)")
            _constructing.cls = None  # once: a __new__ inside __init__ is refused again
            return _original(subclass)

        __new__._decant_guard = True
        cls.__new__ = staticmethod(__new__)
        cls.__class__ = metas[meta]
