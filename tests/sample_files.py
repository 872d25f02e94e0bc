"""Small valid scenario and counterexample documents that the CLI tests mutate into bad ones."""

SCENARIO = {
    "schema": "kpverify.scenario",
    "schema_version": 1,
    "operator": {
        "kind": "generalized_play",
        "left": {"kind": "piecewise_linear", "x": [0.0, 1.0], "y": [0.0, 1.0], "extrapolation": "constant"},
        "right": {"kind": "piecewise_linear", "x": [0.5, 1.5], "y": [0.0, 1.0], "extrapolation": "constant"},
    },
    "signal": {"kind": "constant", "value": 0.5},
    "K": 2.0,
    "initial": {"u0": 0.1, "w0": 0.0},
    "t_end": 1.0,
    "second": None,
}
COUNTEREXAMPLE = {
    "schema": "kpverify.counterexample",
    "schema_version": 1,
    "kpverify_version": "0.1.0",
    "claim": "boundedness",
    "variant": "as-stated",
    "case": dict(SCENARIO, type="scenario"),
}
