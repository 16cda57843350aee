"""The examples that end every command's ``--help`` (each one is run by the tests' parser)."""

EXAMPLES = {
    "show": [
        "scp show five_bar_paper",
        "scp show delta_line -f json",
        "scp show hexa_paper --set start.s=0.05 -v",
    ],
    "classify": [
        "scp classify five_bar_paper",
        "scp classify hexa_paper -f json -o results/",
        "scp classify examples/five_bar_bifurcation.yaml --fail-on S3,S4 -q",
        "scp classify five_bar_paper --direction both --plot",
    ],
    "track": [
        "scp track five_bar_paper",
        "scp track five_bar_paper --duration 300 -o run/ -q",
        "scp track hexa_paper --max-error 1e-9 --plot --plot-format svg",
        "scp track delta_line --gain [5,10,20] -f csv",
    ],
    "compare": [
        "scp compare five_bar_paper",
        "scp compare five_bar_paper --joint-speed-limit 5 -f csv",
        "scp compare hexa_paper -f json",
    ],
    "scenarios": [
        "scp scenarios",
        "scp scenarios five_bar_paper > my_scenario.yaml",
        "scp scenarios -q",
    ],
    "mechanisms": [
        "scp mechanisms",
        "scp mechanisms delta_williams",
        "scp mechanisms -v -f csv",
    ],
    "map": [
        "scp map five_bar_paper",
        "scp map rrr3_spline -o rrr3_map.svg",
        "scp map five_bar_paper --path start=[0,-1.5] --path angle=120deg",
        "scp map five_bar_paper -r 600 --no-events",
    ],
    "animate": [
        "scp animate five_bar_paper",
        "scp animate hexa_paper -o hexa.gif --frames 120",
        "scp animate rrr3_spline --duration 5 --fps 20",
    ],
    "schema": [
        "scp schema > scenario.schema.json",
        "scp schema -o .vscode/scenario.schema.json",
    ],
    "validate": [
        "scp validate my_scenario.yaml",
        "scp validate examples/*.yaml -q",
        "scp validate five_bar_paper hexa_paper",
    ],
    "sweep": [
        "scp sweep examples/sweep_five_bar_angles.yaml --locate -o atlas/",
        "scp sweep family.yaml --fail-on S3,S4,failed -q",
        "scp sweep family.yaml --scheduler tcp://10.0.0.5:8786 -f json",
        "scp sweep family.yaml --dry-run --sweep-set vary.path.angle.num=19",
    ],
    "check": [
        "scp check examples/ --fail-on S3,S4",
        "scp check cells/ --fail-on B --max-error 1e-9 --junit check.xml",
        "scp check five_bar_paper hexa_paper --max-error 1e-6 -q",
    ],
}


def epilog(command: str) -> str:
    """The ``Examples:`` block of a command's help (kept as written by click's ``\\b``)."""
    lines = "\n".join(f"  {e}" for e in EXAMPLES[command])
    return f"\b\nExamples:\n{lines}"
