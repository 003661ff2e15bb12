"""Run metadata of a :class:`~contactnet.io.SnapshotStore`: a JSON dict-like view."""

from __future__ import annotations

import copy
import json
import weakref
from collections.abc import MutableMapping

import numpy as np

from ..errors import ValidationError

__all__ = ["StoreMetadata", "to_json_value", "json_default"]


def json_default(obj):
    if isinstance(obj, np.ndarray):
        return obj.tolist()
    if isinstance(obj, np.generic):
        return obj.item()
    raise TypeError(f"value of type {type(obj).__name__} is not JSON-serialisable")


def to_json_value(value, name):
    try:
        return json.loads(json.dumps(value, default=json_default, allow_nan=True))
    except (TypeError, ValueError) as exc:
        raise ValidationError(f"metadata {name!r} must be JSON-serialisable ({exc})", name=name) from None


class StoreMetadata(MutableMapping):
    """Dict-like view of a store's run metadata; writes go through to the file.

    Reading returns copies: ``store.metadata["units"]["length"] = "m"`` does
    not change the file; assign the whole entry instead.
    """

    def __init__(self, store: "SnapshotStore"):
        self._ref = weakref.ref(store)   # no cycle: a dropped store closes at once

    @property
    def _store(self) -> "SnapshotStore":
        store = self._ref()
        if store is None:
            raise ValidationError("the store of this metadata view was closed and released", name="metadata")
        return store

    def _data(self) -> dict:
        return self._store._catalog["metadata"]

    def __getitem__(self, key):
        return copy.deepcopy(self._data()[key])

    def __iter__(self):
        return iter(list(self._data()))

    def __len__(self):
        return len(self._data())

    def __setitem__(self, key, value):
        self._store.set_metadata({key: value})

    def __delitem__(self, key):
        if key not in self._data():
            raise KeyError(key)
        self._store._change_metadata({}, delete=(key,))

    def update(self, *args, **kwargs):
        self._store.set_metadata(dict(*args, **kwargs))

    def __repr__(self):
        return f"StoreMetadata({self._data()!r})"

    def to_dict(self) -> dict:
        """A deep copy of the metadata as a plain dict."""
        return copy.deepcopy(self._data())
