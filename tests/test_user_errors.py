"""Every listed user error names a class that exists, so that moving one is noticed
(evbots/user_errors.py; docs/limits.md, "Start-up")."""

import importlib

import pytest

from evbots.user_errors import USER_ERROR_NAMES, is_user_error


@pytest.mark.parametrize("name", sorted(USER_ERROR_NAMES))
def test_each_listed_user_error_is_an_exception_class_of_that_module(name):
    module, _, qualname = name.partition(":")
    cls = getattr(importlib.import_module(module), qualname)
    assert issubclass(cls, Exception) and is_user_error(cls("bad value"))


def test_a_subclass_of_a_user_error_is_one_and_other_errors_are_not():
    from evbots.studies.layout import StudyError

    class Narrower(StudyError):
        pass

    assert is_user_error(Narrower("x"))
    assert not is_user_error(RuntimeError("x"))
