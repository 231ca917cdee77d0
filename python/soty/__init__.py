"""soty's files from Python: game logs, labels, datasets and models (docs/formats.md).

    import soty
    log = soty.open_log("GAME.h5")          # .time (N,), .ball (N, 2), .robots (N, K, 3), .events
    labels = soty.open_labels(log.labels_path)   # GAME.labels.h5 beside it; len(labels)
    data = soty.open_dataset("DATASET.h5")  # .x (N, 10), .y (N,)
    model = soty.open_model("MODEL.h5")     # .predict(X) (N, 2) outputs, .classify(X) classes

Pure Python on numpy and h5py. The readers follow the schema tables of soty._schema (one entry
per dataset and attribute: path, kind, dtype, shape, unit, version since), check the format
name and version, and raise soty.DataError naming the file and the field.
"""
import os

import h5py
import numpy as np

from . import _schema

__all__ = ["ACTIONS", "CLASSES", "KNOWN_CLASSES", "PAPER_CLASSES", "DEFENCE_ACTIONS",
           "EVENT_KINDS", "DataError", "GameLog", "Labels", "Dataset",
           "Model", "open_log", "open_labels", "open_dataset", "open_model", "labels_path_for"]

# The ids the files store (soty/agent/action.hpp, soty/features/labels.hpp,
# soty/features/play.hpp); a game log names them in /action@description and /events@kinds,
# and tests/integration/python_package_test.cpp checks that they agree.
ACTIONS = {"unknown": -1, "shoot": 1, "intercept_ball": 2, "position_to_shoot": 3,
           "sweep_ball": 4, "stop": 5, "block": 6}
CLASSES = {"none": 0, "sweep_ball": 1, "block": 2}
# Class sets (docs/formats.md, "Class sets"): the names soty knows, the paper's set (the
# default, and every file without a `classes` attribute), and the defence moves' action ids
# (game logs' /action description lists 1-6 only).
KNOWN_CLASSES = ("sweep_ball", "block", "guard", "keeper_out", "clear_wing")
PAPER_CLASSES = ("sweep_ball", "block")
DEFENCE_ACTIONS = {"guard": 7, "keeper_out": 8, "clear_wing": 9}
EVENT_KINDS = {"kickoff": 0, "goal": 1, "free_ball": 2, "end": 3, "penalty_kick": 4,
               "free_kick": 5, "goal_kick": 6}

_VERSIONS = {"soty.gamelog": (1, 2), "soty.labels": (1,), "soty.dataset": (1,),
             "soty.model": (1,)}


class DataError(ValueError):
    """A file that is not what its reader expects: `FILE: FIELD: message`, as soty's own."""

    def __init__(self, path, field, message):
        self.path, self.field = path, field
        super().__init__(f"{path}: {field}: {message}" if field else f"{path}: {message}")


def labels_path_for(log_path):
    """GAME.h5 -> GAME.labels.h5 in the same folder (io::LabelsPathFor)."""
    root, ext = os.path.splitext(log_path)
    return root + ".labels.h5" if ext == ".h5" else log_path + ".labels.h5"


def _text(v):
    if isinstance(v, bytes):
        return v.decode("utf-8")
    if isinstance(v, np.ndarray) and v.dtype.kind in "OS":
        return [_text(x) for x in v.tolist()]
    if isinstance(v, np.ndarray):
        return v
    if isinstance(v, np.generic):
        return v.item()
    return v


def _dtype_ok(stored, listed):
    if listed == "str":
        return stored.kind in "OSU"
    if listed.startswith("compound"):
        return stored.names is not None
    want = np.dtype(listed)
    if want.kind == "f":
        return stored.kind == "f"
    if want.kind in "iu":  # a narrower integer may be stored where a wider one is listed
        return stored.kind in "iu" and stored.itemsize <= want.itemsize
    return stored == want


class _File:
    """One file read by its schema table: self.fields[path] = value (numpy arrays, str, int,
    float), absent entries missing from the dict."""

    def __init__(self, path, table, fmt):
        self.path = os.fspath(path)
        if not os.path.exists(self.path):
            raise DataError(self.path, "", "no such file")
        try:
            f = h5py.File(self.path, "r")
        except OSError:
            try:  # a log still being written (or cut): SWMR read
                f = h5py.File(self.path, "r", swmr=True)
            except OSError as e:
                raise DataError(self.path, "", f"not an HDF5 file, or damaged: {e}") from None
        with f:
            found = _text(f.attrs.get("format", ""))
            if found != fmt:
                raise DataError(self.path, "/@format", f"is {found or 'no soty file'}, not {fmt}")
            self.version = int(f.attrs.get("version", 0))
            if self.version not in _VERSIONS[fmt]:
                raise DataError(self.path, "/@version", f"version {self.version} is not supported")
            self.fields = {}
            for entry in table:
                if entry["since"] > self.version:
                    continue
                p = entry["path"]
                if "{" in p:  # per-layer entries: read by the model reader
                    continue
                obj_path, _, attr = p.partition("@")
                if entry["kind"] == "attribute":
                    holder = f if not attr else f.get(obj_path)
                    name = attr or obj_path
                    if holder is None or name not in holder.attrs:
                        continue
                    value = holder.attrs[name]
                    stored = np.asarray(value).dtype
                    if not _dtype_ok(stored, entry["dtype"]):
                        raise DataError(self.path, "/@" + p, f"wrong type: stored as {stored}, "
                                        f"expected {entry['dtype']}")
                    self.fields[p] = _text(value)
                else:
                    if obj_path not in f:
                        continue
                    d = f[obj_path]
                    if not _dtype_ok(d.dtype, entry["dtype"]):
                        raise DataError(self.path, "/" + p, f"wrong type: stored as {d.dtype}, "
                                        f"expected {entry['dtype']}")
                    if entry["dtype"] == "str":
                        value = np.array(d.asstr()[:], dtype=object) if d.shape[0] else \
                            np.array([], dtype=object)
                    else:
                        value = d[:]
                    if len(entry["shape"]) != value.ndim:
                        raise DataError(self.path, "/" + p, f"wrong shape: {list(value.shape)}")
                    self.fields[p] = value
            self._extra(f)

    def _extra(self, f):
        pass

    def need(self, p):
        if p not in self.fields:
            raise DataError(self.path, "/" + p if "@" not in p else "/" + p, "missing")
        return self.fields[p]

    @property
    def attrs(self):
        """The file's attributes (root and dataset attributes as `dataset@name`)."""
        return {p: v for p, v in self.fields.items()
                if any(e["path"] == p and e["kind"] == "attribute" for e in self._table)}


class GameLog(_File):
    """A game log: .time (N,) s, .ball (N, 2) m, .robots (N, K, 3) m, m, rad, .action (N, K),
    .events (structured: frame, kind, team), .ball_observed (N,), .robots_observed (N, K)
    (all ones in a version 1 log), .wheels (N, K, 2) rad/s or None, .robot_team, .robot_id,
    and the root attributes (.attrs, and .uuid, .source, .frame_period, .team_names, ...)."""

    _table = _schema.GAME_LOG

    def __init__(self, path):
        super().__init__(path, self._table, "soty.gamelog")
        self.time = self.need("time")
        n = len(self.time)
        self.robot_team = self.need("robot_team")
        self.robot_id = self.need("robot_id")
        k = len(self.robot_team)
        # A killed writer may leave rows beyond /time: the frames are what /time counts.
        self.ball = self.need("ball")[:n]
        self.robots = self.need("robots")[:n]
        self.action = self.need("action")[:n]
        self.events = self.need("events")
        self.wheels = self.fields.get("wheels")
        self.ball_observed = self.fields.get("ball_observed", np.ones(n, dtype=np.uint8))[:n]
        self.robots_observed = self.fields.get("robots_observed",
                                               np.ones((n, k), dtype=np.uint8))[:n]
        for name in ("uuid", "source", "frame_period", "seed", "team_names", "team_sides",
                     "created_at", "notes", "field_name"):
            setattr(self, name, self.fields.get(name))
        self.labels_path = labels_path_for(self.path)

    @property
    def num_frames(self):
        return len(self.time)

    @property
    def num_robots(self):
        return len(self.robot_team)

    def robot_index(self, team, robot_id=0):
        """Index k of the robot of `team` with `robot_id` in .robots, or -1."""
        hit = np.flatnonzero((self.robot_team == team) & (self.robot_id == robot_id))
        return int(hit[0]) if len(hit) else -1

    def goals(self, team=None):
        """Frames of the goals (of `team` only, if given)."""
        e = self.events
        sel = e["kind"] == EVENT_KINDS["goal"]
        if team is not None:
            sel &= e["team"] == team
        return e["frame"][sel]


def _class_set(path, field, names):
    """The class names of a file as a tuple, checked as soty checks them (soty::ClassSet)."""
    names = tuple(str(n) for n in names)
    if not names:
        raise DataError(path, field, "the class set is empty (give at least one class)")
    for i, n in enumerate(names):
        if n == "none":
            raise DataError(path, field, "'none' is not a class of the set (it is always value 0)")
        if n not in KNOWN_CLASSES:
            raise DataError(path, field,
                            f"unknown class '{n}' (known: {', '.join(KNOWN_CLASSES)})")
        if n in names[:i]:
            raise DataError(path, field, f"class '{n}' is given twice")
    return names


class Labels(_File):
    """A labels file: .start, .end (inclusive frames), .cls (0 none, i + 1 the i-th name of
    .classes: 1 sweep_ball, 2 block for the paper's set), .annotator, .edited_at; .log_uuid,
    .log_num_frames, .classes (the file's class set); len() = intervals; iterating gives
    (start, end, class, annotator) tuples."""

    _table = _schema.LABELS

    def __init__(self, path, log=None):
        super().__init__(path, self._table, "soty.labels")
        self.start = self.need("start_frame")
        self.end = self.need("end_frame")
        self.cls = self.need("class")
        self.annotator = [str(a) for a in self.need("annotator")]
        self.edited_at = self.need("edited_at")
        self.log_uuid = self.need("log_uuid")
        self.log_num_frames = int(self.need("log_num_frames"))
        self.uuid = self.fields.get("uuid")
        self.classes = _class_set(self.path, "/@classes",
                                  self.fields.get("classes", PAPER_CLASSES))
        if log is not None and log.uuid != self.log_uuid:
            raise DataError(self.path, "/@log_uuid",
                            f"labels were made for log {self.log_uuid}, not {log.uuid}")

    def __len__(self):
        return len(self.start)

    def __iter__(self):
        for i in range(len(self)):
            yield int(self.start[i]), int(self.end[i]), int(self.cls[i]), self.annotator[i]

    @property
    def intervals(self):
        return list(self)

    def of_class(self, name):
        """The (start, end) frames of the intervals of class `name` (none or one of .classes)."""
        c = ("none",) + self.classes
        c = c.index(name)
        return [(s, e) for s, e, k, _ in self if k == c]


class Dataset(_File):
    """A dataset: .x (N, 10) raw SI situation variables, .y (N,) classes (values of .classes,
    the class set, as in a labels file), .feature_names, .sources (log UUIDs), .source (N,)
    index into them, .frame (N,)."""

    _table = _schema.DATASET

    def __init__(self, path):
        super().__init__(path, self._table, "soty.dataset")
        self.x = self.need("X")
        self.y = self.need("y")
        self.feature_names = list(self.need("X@feature_names"))
        self.sources = [str(s) for s in self.fields.get("sources", [])]
        self.source = self.need("source")
        self.frame = self.need("frame")
        self.uuid = self.fields.get("uuid")
        self.notes = self.fields.get("notes")
        self.classes = _class_set(self.path, "/@classes",
                                  self.fields.get("classes", PAPER_CLASSES))

    def __len__(self):
        return len(self.y)


class Model(_File):
    """A trained intervention module: .predict(X) the network's outputs (N, outputs) for raw
    inputs X (N, inputs) and .classify(X) the class the player takes: the largest output (the
    first on ties) when it reaches .threshold, else none (0). .classes is the model's class
    set (its .output_names); a model of the paper's two classes, in either order, gives their
    values 1 sweep_ball, 2 block, any other i + 1 for its i-th output (rules::OutputMap)."""

    _table = _schema.MODEL

    def _extra(self, f):
        sizes = self.need("layer_sizes")
        self.weights, self.biases = [], []
        for entry in self._table:
            if "{l}" not in entry["path"]:
                continue
            for l in range(len(sizes) - 1):
                p = entry["path"].format(l=l)
                if p not in f:
                    raise DataError(self.path, "/" + p, "missing")
                d = f[p]
                if not _dtype_ok(d.dtype, entry["dtype"]):
                    raise DataError(self.path, "/" + p, f"wrong type: stored as {d.dtype}")
                (self.weights if p.endswith("weights") else self.biases).append(d[:])
        for l, (w, b) in enumerate(zip(self.weights, self.biases)):
            if w.shape != (sizes[l + 1], sizes[l]) or b.shape != (sizes[l + 1],):
                raise DataError(self.path, f"/layers/{l}/weights",
                                f"shape {list(w.shape)} does not match the layer sizes")

    def __init__(self, path):
        super().__init__(path, self._table, "soty.model")
        self.layer_sizes = [int(s) for s in self.need("layer_sizes")]
        self.slope = float(self.need("slope"))
        self.threshold = float(self.need("threshold"))
        self.mean = self.need("normalizer/mean")
        self.scale = self.need("normalizer/scale")
        self.feature_names = list(self.need("feature_names"))
        self.output_names = list(self.need("output_names"))
        self.uuid = self.fields.get("uuid")
        self.training = {p.split("@", 1)[1]: v for p, v in self.fields.items()
                         if p.startswith("training@")}
        self.classes = _class_set(self.path, "/@output_names", self.output_names)
        paper = sorted(self.classes) == sorted(PAPER_CLASSES)
        self._classes = np.array([CLASSES[n] if paper else i + 1
                                  for i, n in enumerate(self.classes)], dtype=np.int64)

    def predict(self, x):
        """The network's outputs for raw inputs: shape (N, outputs) for x of (N, inputs), or
        (outputs,) for one row. v = W a + b on every layer, phi(v) = 1 / (1 + exp(-slope v))."""
        a = np.asarray(x, dtype=np.float64)
        one = a.ndim == 1
        a = np.atleast_2d(a)
        if a.shape[1] != self.layer_sizes[0]:
            raise ValueError(f"{self.path}: the model takes {self.layer_sizes[0]} inputs, "
                             f"not {a.shape[1]}")
        a = (a - self.mean) / self.scale
        for w, b in zip(self.weights, self.biases):
            a = 1.0 / (1.0 + np.exp(-self.slope * (a @ w.T + b)))
        return a[0] if one else a

    def classify(self, x):
        """The class the player takes for each row (0 none, 1 sweep_ball, 2 block)."""
        y = np.atleast_2d(self.predict(x))
        best = np.argmax(y, axis=1)  # the first on ties, as nn::DecideClass
        top = y[np.arange(len(y)), best]
        out = np.where(top >= self.threshold, self._classes[best], CLASSES["none"])
        return out[0] if np.asarray(x).ndim == 1 else out


def open_log(path):
    """Reads a game log GAME.h5 (soty.gamelog, version 1 or 2)."""
    return GameLog(path)


def open_labels(path, log=None):
    """Reads a labels file GAME.labels.h5; with `log` (a GameLog), checks it is that log's."""
    return Labels(path, log)


def open_dataset(path):
    """Reads a dataset DATASET.h5."""
    return Dataset(path)


def open_model(path):
    """Reads a model MODEL.h5."""
    return Model(path)
