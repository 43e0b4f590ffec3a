"""Ownership of C handles.

Every owned handle is destroyed exactly once: by close(), by leaving a with
block, or by a weakref.finalize when the wrapper is collected (finalizers
also run at interpreter exit, newest first).  A child (volume, grid, scene,
image, noise) holds a strong reference to its Context, inside its finalizer's
arguments too, so whatever order the garbage collector picks, a context is
destroyed only after every child made from it."""

import weakref

from . import _lib


def _destroy(destroy_name, ptr, owner):
    getattr(_lib.lib(), destroy_name)(ptr)
    if owner is not None:
        owner._child_released()


class Handle:
    """Base of the wrappers: ``_ptr`` is the typed ctypes pointer."""

    _destroy_name = None

    def __init__(self, ptr, context, owned=True, parent=None):
        self._ptr = ptr
        self._context = context  # the Context wrapper (None for a Context itself)
        self._parent = parent    # keeps a borrowing object's owner alive
        if owned and ptr:
            if context is not None:
                context._child_acquired()
            self._finalizer = weakref.finalize(self, _destroy, self._destroy_name, ptr, context)
        else:
            self._finalizer = None

    # ctypes passes ._as_parameter_ for this object and errcheck finds the
    # context (for the library's message) through _wisp_ctx.
    @property
    def _as_parameter_(self):
        if not self._ptr:
            raise ValueError("%s is closed" % type(self).__name__)
        return self._ptr

    @property
    def _wisp_ctx(self):
        return self._context._ptr if self._context is not None else None

    @property
    def context(self):
        return self._context

    @property
    def closed(self):
        return not self._ptr

    def close(self):
        """Destroys the handle now (idempotent)."""
        if self._finalizer is not None:
            self._finalizer()
        self._ptr = type(self._ptr)() if self._ptr is not None else None

    def _give_to(self, parent):
        """The C object now belongs to parent (a scene took it): never
        destroy it here, and keep parent alive while this view lives."""
        if self._finalizer is not None:
            self._finalizer.detach()
            self._finalizer = None
            if self._context is not None:
                self._context._child_released()
        self._parent = parent

    def __enter__(self):
        return self

    def __exit__(self, *exc):
        self.close()
        return False
