"""`phri-demo table`: the paper's Tables I and II and McNemar's tests, recomputed from its data.

    phri-demo table --data DIR [--json FILE] [--markdown FILE] [--grouped]

DIR holds the paper's seven CSV files (``1-Dataset_ts_hp_hs_ga_gs.csv`` ... ``7-Dataset_hp.csv``).
"""
from __future__ import annotations

import json
import sys
from pathlib import Path


def add_arguments(parser) -> None:
    parser.add_argument("--data", type=Path, required=True,
                        help="folder with the paper's seven dataset CSVs")
    parser.add_argument("--json", type=Path, default=None, help="also write the results as JSON")
    parser.add_argument("--markdown", type=Path, default=None, help="also write the tables as Markdown")
    parser.add_argument("--grouped", action="store_true",
                        help="episode-grouped folds where a sidecar gives episodes (not the paper's protocol)")


def _pct(value) -> str:
    return "--" if value is None else f"{100 * value:.2f}"


def _table(headers: list[str], rows: list[list[str]], markdown: bool) -> str:
    if markdown:
        lines = ["| " + " | ".join(headers) + " |", "|" + "|".join("---" for _ in headers) + "|"]
        lines += ["| " + " | ".join(row) + " |" for row in rows]
        return "\n".join(lines)
    widths = [max(len(h), *(len(r[i]) for r in rows)) for i, h in enumerate(headers)]
    fmt = lambda cells: "  ".join(c.ljust(w) for c, w in zip(cells, widths)).rstrip()  # noqa: E731
    return "\n".join([fmt(headers), fmt(["-" * w for w in widths])] + [fmt(r) for r in rows])


def render(result, markdown: bool = False) -> str:
    from pipeline.models import MODEL_TITLES
    from pipeline.paper_results import PAPER_MCNEMAR_CLAIMS, paper_says_different

    h = (lambda s: f"## {s}") if markdown else (lambda s: f"{s}\n{'=' * len(s)}")
    out = [h("Table I: 5-fold cross-validation on the paper's data (ours beside the paper's)"),
           "Positive = intentional. `spec` = TN/(TN+FP), what the paper prints as \"Recl\"; "
           "`F1p` = harmonic mean of precision and spec, what it prints as \"F1\"; `recall` and "
           "`F1` are the true ones. Percent.", ""]
    headers = ["model", "file", "features", "TP", "TN", "FP", "FN", "paper TP/TN/FP/FN",
               "prec", "spec", "F1p", "paper F1p", "recall", "F1", "same counts"]
    rows = []
    for r in result.rows:
        c, p = r.counts, r.paper
        rows.append([MODEL_TITLES[r.model], str(r.file_index), r.features, str(c.tp), str(c.tn),
                     str(c.fp), str(c.fn), f"{p.tp}/{p.tn}/{p.fp}/{p.fn}", _pct(c.precision),
                     _pct(c.specificity), _pct(c.f1_paper),
                     "--" if p.f1_printed is None else f"{p.f1_printed:.2f}", _pct(c.recall), _pct(c.f1),
                     "yes" if r.matches_paper else "no"])
    out += [_table(headers, rows, markdown), ""]
    out.append(f"Rows with the paper's confusion counts: {result.n_matching} of {len(result.rows)}.")
    differing = [r for r in result.rows if r.reason]
    if differing:
        out += ["", "Why the other rows differ:", ""]
        out += [f"- {MODEL_TITLES[r.model]}, file {r.file_index} ({r.features}): {r.reason}" for r in differing]

    out += ["", h("Table II: means over the four models per feature set"),
            "Undefined values (0/0) are left out of the means, as in the paper.", ""]
    headers = ["features", "F1p", "prec", "spec", "paper F1p", "paper prec", "paper spec", "recall", "F1"]
    rows = [[t.features, _pct(t.f1_paper), _pct(t.precision), _pct(t.specificity),
             f"{t.paper[0]:.2f}", f"{t.paper[1]:.2f}", f"{t.paper[2]:.2f}", _pct(t.recall), _pct(t.f1)]
            for t in result.table2]
    out += [_table(headers, rows, markdown), ""]

    def mcnemar_block(title, tests, claim, name=lambda s: s):
        headers = ["a", "b", "n01 (a wrong, b right)", "n10 (a right, b wrong)", "p", "differ at 0.01"]
        rows = [[name(m.a), name(m.b), str(m.n01), str(m.n10), f"{m.p:.3g}", "yes" if m.significant else "no"]
                for m in tests]
        agree = sum(m.significant == paper_says_different(m.a, m.b) for m in tests)
        return [h(title), f"The paper: {claim}.", "", _table(headers, rows, markdown), "",
                f"Agreement with the paper's verdicts: {agree} of {len(tests)} pairs.", ""]

    out += mcnemar_block("McNemar (exact binomial), the four models on file 1", result.mcnemar_models,
                         PAPER_MCNEMAR_CLAIMS["models_file1"], lambda m: MODEL_TITLES[m])
    if result.mcnemar_feature_sets:
        out += mcnemar_block("McNemar (exact binomial), the seven feature sets with kNN-11",
                             result.mcnemar_feature_sets, PAPER_MCNEMAR_CLAIMS["feature_sets_knn11"])
    out += [f"Note: {n}" for n in result.notes]
    return "\n".join(out) + "\n"


def run(args) -> int:
    from demo.commands._checks import output_file
    from pipeline.errors import InputError
    from pipeline.reproduction import find_paper_files, reproduce_tables

    if args.data.is_file():
        raise InputError(f"--data {args.data}: is a file; give the folder that holds the paper's seven CSVs")
    if args.data.is_dir():  # the output checks may need the folder's files (never to be written over)
        for option, path in (("--json", args.json), ("--markdown", args.markdown)):
            if path is not None:
                output_file(path, option)
    find_paper_files(args.data)  # before the banner: every option is checked before any work

    def progress(message: str) -> None:
        print(f"  {message}", file=sys.stderr, flush=True)

    print(f"Running the paper's protocol on {args.data} ...", file=sys.stderr)
    result = reproduce_tables(args.data, grouped=args.grouped, progress=progress)
    print(render(result))
    if args.json:
        args.json.write_text(json.dumps(result.to_dict(), indent=2) + "\n")
        print(f"wrote {args.json}")
    if args.markdown:
        args.markdown.write_text(render(result, markdown=True))
        print(f"wrote {args.markdown}")
    return 0
