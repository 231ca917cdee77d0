# Generated from the C++ schema tables (lib/src/io/schema.cpp) by tests/io/schema_test.cpp (SOTY_UPDATE_SCHEMA=1 ctest --test-dir build -R '^schema_test$'); do not edit.
"""The entries of soty's HDF5 files (docs/formats.md), one list per format.

path: inside the file, no leading '/'; "NAME" is an attribute of the root, "OBJ@NAME" one of
the dataset or group OBJ, "{l}" stands for each weight layer 0, 1, ...
shape: ints and dimension names; () for a scalar. since: the first format version with it.
optional: may be absent from a file of a version that has it. A "compound" lists its fields.
"""

VERSIONS = {"soty.gamelog": 2, "soty.labels": 1, "soty.dataset": 1, "soty.model": 1}

GAME_LOG = [  # one dict per HDF5 dataset or attribute, in file order
    {"path": "format", "kind": "attribute", "dtype": "str", "shape": (), "unit": "", "since": 1, "optional": False},
    {"path": "version", "kind": "attribute", "dtype": "int32", "shape": (), "unit": "", "since": 1, "optional": False},
    {"path": "uuid", "kind": "attribute", "dtype": "str", "shape": (), "unit": "", "since": 1, "optional": False},
    {"path": "field_name", "kind": "attribute", "dtype": "str", "shape": (), "unit": "", "since": 1, "optional": False},
    {"path": "field_length", "kind": "attribute", "dtype": "float64", "shape": (), "unit": "m", "since": 1, "optional": False},
    {"path": "field_width", "kind": "attribute", "dtype": "float64", "shape": (), "unit": "m", "since": 1, "optional": False},
    {"path": "field_goal_width", "kind": "attribute", "dtype": "float64", "shape": (), "unit": "m", "since": 1, "optional": False},
    {"path": "field_goal_depth", "kind": "attribute", "dtype": "float64", "shape": (), "unit": "m", "since": 1, "optional": False},
    {"path": "field_corner", "kind": "attribute", "dtype": "float64", "shape": (), "unit": "m", "since": 1, "optional": False},
    {"path": "field_wall_thickness", "kind": "attribute", "dtype": "float64", "shape": (), "unit": "m", "since": 1, "optional": False},
    {"path": "field_centre_circle_radius", "kind": "attribute", "dtype": "float64", "shape": (), "unit": "m", "since": 1, "optional": False},
    {"path": "field_goal_area_depth", "kind": "attribute", "dtype": "float64", "shape": (), "unit": "m", "since": 2, "optional": True},
    {"path": "field_goal_area_width", "kind": "attribute", "dtype": "float64", "shape": (), "unit": "m", "since": 2, "optional": True},
    {"path": "field_penalty_area_depth", "kind": "attribute", "dtype": "float64", "shape": (), "unit": "m", "since": 2, "optional": True},
    {"path": "field_penalty_area_width", "kind": "attribute", "dtype": "float64", "shape": (), "unit": "m", "since": 2, "optional": True},
    {"path": "field_penalty_mark", "kind": "attribute", "dtype": "float64", "shape": (), "unit": "m", "since": 2, "optional": True},
    {"path": "frame_period", "kind": "attribute", "dtype": "float64", "shape": (), "unit": "s", "since": 1, "optional": False},
    {"path": "source", "kind": "attribute", "dtype": "str", "shape": (), "unit": "", "since": 1, "optional": False},
    {"path": "seed", "kind": "attribute", "dtype": "uint64", "shape": (), "unit": "", "since": 1, "optional": False},
    {"path": "team_names", "kind": "attribute", "dtype": "str", "shape": (2,), "unit": "", "since": 1, "optional": False},
    {"path": "team_sides", "kind": "attribute", "dtype": "int32", "shape": (2,), "unit": "", "since": 1, "optional": False},
    {"path": "created_at", "kind": "attribute", "dtype": "str", "shape": (), "unit": "", "since": 1, "optional": False},
    {"path": "notes", "kind": "attribute", "dtype": "str", "shape": (), "unit": "", "since": 1, "optional": False},
    {"path": "robot_team", "kind": "dataset", "dtype": "int32", "shape": ("robots",), "unit": "", "since": 1, "optional": False},
    {"path": "robot_id", "kind": "dataset", "dtype": "int32", "shape": ("robots",), "unit": "", "since": 1, "optional": False},
    {"path": "time", "kind": "dataset", "dtype": "float64", "shape": ("frames",), "unit": "s", "since": 1, "optional": False},
    {"path": "ball", "kind": "dataset", "dtype": "float64", "shape": ("frames", 2), "unit": "m", "since": 1, "optional": False},
    {"path": "robots", "kind": "dataset", "dtype": "float64", "shape": ("frames", "robots", 3), "unit": "m, m, rad", "since": 1, "optional": False},
    {"path": "action", "kind": "dataset", "dtype": "int8", "shape": ("frames", "robots"), "unit": "", "since": 1, "optional": False},
    {"path": "wheels", "kind": "dataset", "dtype": "float64", "shape": ("frames", "robots", 2), "unit": "rad/s", "since": 1, "optional": True},
    {"path": "ball_observed", "kind": "dataset", "dtype": "uint8", "shape": ("frames",), "unit": "", "since": 2, "optional": False},
    {"path": "robots_observed", "kind": "dataset", "dtype": "uint8", "shape": ("frames", "robots"), "unit": "", "since": 2, "optional": False},
    {"path": "events", "kind": "dataset", "dtype": "compound", "shape": ("events",), "unit": "", "since": 1, "optional": False, "fields": (("frame", "int64"), ("kind", "int32"), ("team", "int32"))},
]

LABELS = [  # one dict per HDF5 dataset or attribute, in file order
    {"path": "format", "kind": "attribute", "dtype": "str", "shape": (), "unit": "", "since": 1, "optional": False},
    {"path": "version", "kind": "attribute", "dtype": "int32", "shape": (), "unit": "", "since": 1, "optional": False},
    {"path": "uuid", "kind": "attribute", "dtype": "str", "shape": (), "unit": "", "since": 1, "optional": False},
    {"path": "log_uuid", "kind": "attribute", "dtype": "str", "shape": (), "unit": "", "since": 1, "optional": False},
    {"path": "log_num_frames", "kind": "attribute", "dtype": "int64", "shape": (), "unit": "", "since": 1, "optional": False},
    {"path": "classes", "kind": "attribute", "dtype": "str", "shape": ("classes",), "unit": "", "since": 1, "optional": True},
    {"path": "start_frame", "kind": "dataset", "dtype": "int64", "shape": ("intervals",), "unit": "", "since": 1, "optional": False},
    {"path": "end_frame", "kind": "dataset", "dtype": "int64", "shape": ("intervals",), "unit": "", "since": 1, "optional": False},
    {"path": "class", "kind": "dataset", "dtype": "int8", "shape": ("intervals",), "unit": "", "since": 1, "optional": False},
    {"path": "annotator", "kind": "dataset", "dtype": "str", "shape": ("intervals",), "unit": "", "since": 1, "optional": False},
    {"path": "edited_at", "kind": "dataset", "dtype": "float64", "shape": ("intervals",), "unit": "s", "since": 1, "optional": False},
]

DATASET = [  # one dict per HDF5 dataset or attribute, in file order
    {"path": "format", "kind": "attribute", "dtype": "str", "shape": (), "unit": "", "since": 1, "optional": False},
    {"path": "version", "kind": "attribute", "dtype": "int32", "shape": (), "unit": "", "since": 1, "optional": False},
    {"path": "uuid", "kind": "attribute", "dtype": "str", "shape": (), "unit": "", "since": 1, "optional": False},
    {"path": "notes", "kind": "attribute", "dtype": "str", "shape": (), "unit": "", "since": 1, "optional": False},
    {"path": "classes", "kind": "attribute", "dtype": "str", "shape": ("classes",), "unit": "", "since": 1, "optional": True},
    {"path": "X", "kind": "dataset", "dtype": "float64", "shape": ("rows", 10), "unit": "rad, rad, m, m, m, m, m, m, m/s, m/s", "since": 1, "optional": False},
    {"path": "X@feature_names", "kind": "attribute", "dtype": "str", "shape": (10,), "unit": "", "since": 1, "optional": False},
    {"path": "y", "kind": "dataset", "dtype": "int8", "shape": ("rows",), "unit": "", "since": 1, "optional": False},
    {"path": "sources", "kind": "dataset", "dtype": "str", "shape": ("sources",), "unit": "", "since": 1, "optional": False},
    {"path": "source", "kind": "dataset", "dtype": "int32", "shape": ("rows",), "unit": "", "since": 1, "optional": False},
    {"path": "frame", "kind": "dataset", "dtype": "int64", "shape": ("rows",), "unit": "", "since": 1, "optional": False},
]

MODEL = [  # one dict per HDF5 dataset or attribute, in file order
    {"path": "format", "kind": "attribute", "dtype": "str", "shape": (), "unit": "", "since": 1, "optional": False},
    {"path": "version", "kind": "attribute", "dtype": "int32", "shape": (), "unit": "", "since": 1, "optional": False},
    {"path": "uuid", "kind": "attribute", "dtype": "str", "shape": (), "unit": "", "since": 1, "optional": False},
    {"path": "slope", "kind": "attribute", "dtype": "float64", "shape": (), "unit": "", "since": 1, "optional": False},
    {"path": "threshold", "kind": "attribute", "dtype": "float64", "shape": (), "unit": "", "since": 1, "optional": False},
    {"path": "activation", "kind": "attribute", "dtype": "str", "shape": (), "unit": "", "since": 1, "optional": False},
    {"path": "feature_names", "kind": "attribute", "dtype": "str", "shape": ("inputs",), "unit": "", "since": 1, "optional": False},
    {"path": "output_names", "kind": "attribute", "dtype": "str", "shape": ("outputs",), "unit": "", "since": 1, "optional": False},
    {"path": "layer_sizes", "kind": "dataset", "dtype": "int32", "shape": ("layers+1",), "unit": "", "since": 1, "optional": False},
    {"path": "layers/{l}/weights", "kind": "dataset", "dtype": "float64", "shape": ("layer_sizes[l+1]", "layer_sizes[l]"), "unit": "", "since": 1, "optional": False},
    {"path": "layers/{l}/bias", "kind": "dataset", "dtype": "float64", "shape": ("layer_sizes[l+1]",), "unit": "", "since": 1, "optional": False},
    {"path": "normalizer@description", "kind": "attribute", "dtype": "str", "shape": (), "unit": "", "since": 1, "optional": False},
    {"path": "normalizer/mean", "kind": "dataset", "dtype": "float64", "shape": ("inputs",), "unit": "", "since": 1, "optional": False},
    {"path": "normalizer/scale", "kind": "dataset", "dtype": "float64", "shape": ("inputs",), "unit": "", "since": 1, "optional": False},
    {"path": "training@dataset_uuid", "kind": "attribute", "dtype": "str", "shape": (), "unit": "", "since": 1, "optional": False},
    {"path": "training@epochs", "kind": "attribute", "dtype": "int32", "shape": (), "unit": "", "since": 1, "optional": False},
    {"path": "training@final_loss", "kind": "attribute", "dtype": "float64", "shape": (), "unit": "", "since": 1, "optional": False},
    {"path": "training@val_accuracy", "kind": "attribute", "dtype": "float64", "shape": (), "unit": "", "since": 1, "optional": False},
    {"path": "training@seed", "kind": "attribute", "dtype": "uint64", "shape": (), "unit": "", "since": 1, "optional": False},
    {"path": "training@loss", "kind": "attribute", "dtype": "str", "shape": (), "unit": "", "since": 1, "optional": False},
    {"path": "training@learning_rate", "kind": "attribute", "dtype": "float64", "shape": (), "unit": "", "since": 1, "optional": False},
    {"path": "training@momentum", "kind": "attribute", "dtype": "float64", "shape": (), "unit": "", "since": 1, "optional": False},
    {"path": "training@batch_size", "kind": "attribute", "dtype": "int32", "shape": (), "unit": "", "since": 1, "optional": False},
    {"path": "training@soty_version", "kind": "attribute", "dtype": "str", "shape": (), "unit": "", "since": 1, "optional": False},
]
