"""`phri-demo table`, `train` and `eval`: the paper's tables from its data, model files, evaluation."""
from __future__ import annotations

import json

import numpy as np
import pytest

from demo import cli
from demo import classifier as robot_model
from pipeline.datasets import Dataset, Sidecar, write_dataset
from pipeline.feature_sets import PAPER_FEATURE_SETS
from pipeline.model_io import load_model
from pipeline.scaling import FeatureScaling
from pipeline.paper_results import PAPER_ROWS, PAPER_TABLE1

# Rows that must reproduce exactly with scikit-learn 1.9 (SVM and kNN are deterministic; the
# MLP rows are only counted, they move with library numerics).
DETERMINISTIC_MATCHES = ({("svm", i) for i in range(1, 8)} | {("knn11", i) for i in (2, 5, 7)}
                         | {("knn51", i) for i in (1, 2, 3, 4)})


@pytest.fixture(scope="module")
def table_json(wong2023_dir, tmp_path_factory):
    out = tmp_path_factory.mktemp("table")
    assert cli.main(["table", "--data", str(wong2023_dir / "datasets"), "--json", str(out / "t.json"),
                     "--markdown", str(out / "t.md")]) == 0
    return json.loads((out / "t.json").read_text()), (out / "t.md").read_text()


def test_table_reproduces_the_papers_counts(table_json):
    result, markdown = table_json
    rows = result["rows"]
    assert len(rows) == 28
    assert {r["model"] for r in rows} == {"svm", "nn", "knn11", "knn51"}
    matching = {(r["model"], int(r["file"].split("-")[0])) for r in rows if r["matches_paper"]}
    assert len(matching) >= 18 and DETERMINISTIC_MATCHES <= matching
    for r in rows:
        paper = PAPER_ROWS[r["model"], int(r["file"].split("-")[0])]
        assert r["paper"]["tp"] == paper.tp and r["features"] == PAPER_FEATURE_SETS[paper.file - 1].name
        assert r["tp"] + r["tn"] + r["fp"] + r["fn"] == 3002
        if r["matches_paper"]:
            assert r["reason"] is None
            if paper.f1_printed is None:
                assert r["f1_paper"] is None
            else:
                assert abs(100 * r["f1_paper"] - paper.f1_printed) <= 0.01
        else:
            assert r["reason"] and "\n" not in r["reason"]
    knn6 = next(r for r in rows if r["model"] == "knn11" and r["file"].startswith("6-"))
    assert not knn6["matches_paper"] and "tie-breaking" in knn6["reason"]
    assert "| kNN-11 | 3 | TS+HP+GA+GS |" in markdown


def test_table_mcnemar_and_table2(table_json):
    result, _ = table_json
    tests = result["mcnemar"]
    assert len(tests) == 6 + 21
    assert all(set(t) >= {"a", "b", "n01", "n10", "p", "significant"} for t in tests)
    assert all(t["significant"] == (t["p"] < 0.01) for t in tests)
    pair = next(t for t in tests if {t["a"], t["b"]} == {"knn11", "knn51"})
    assert not pair["significant"]  # as the paper: kNN-11 and kNN-51 do not differ
    assert [t["features"] for t in result["table2"]] == [fs.name for fs in PAPER_FEATURE_SETS]


def synthetic_file(path, seed=0, episodes=10):
    rng = np.random.default_rng(seed)
    n = episodes * 20
    X = rng.random((n, 5))
    X[:, 0] = rng.integers(0, 2, n)
    y = ((X[:, 0] == 1) & (X[:, 1] < 0.5) & (X[:, 2] < 0.5)).astype(int)
    side = Sidecar(np.repeat([f"ep{i}" for i in range(episodes)], 20), np.tile(np.arange(20) * 0.25, episodes), y)
    write_dataset(path, Dataset(X, y, side))
    return path


def test_train_writes_a_model_file_with_the_datas_scaling(tmp_path, capsys):
    data = synthetic_file(tmp_path / "syn.csv")
    (tmp_path / "syn.scaling.json").write_text(json.dumps(
        {"d_max_m": 1.5, "d_dot_max_mps": 2.5, "alpha_max_rad": 3.0, "alpha_dot_max_radps": 10.0}))
    out = tmp_path / "model.json"
    assert cli.main(["train", "--data", str(data), "--features", "TS+HP+GA", "--out", str(out)]) == 0
    model = load_model(out, "TS+HP+GA")
    assert model.scaling.d_max_m == 1.5 and "syn.scaling.json" in model.scaling_source
    assert model.training_data["rows"] == 200 and len(model.training_data["sha256"]) == 64
    assert "wrote" in capsys.readouterr().out


def test_train_without_a_scaling_file_takes_the_default_datas_as_the_robot_does(tmp_path):
    from demo.classifier import scaling_for, train_robot_model

    data = synthetic_file(tmp_path / "plain.csv")
    out = tmp_path / "model.json"
    assert cli.main(["train", "--data", str(data), "--out", str(out)]) == 0
    model = load_model(out)
    assert model.scaling == scaling_for(data)[0] == train_robot_model(data).scaling
    assert model.scaling.d_max_m != FeatureScaling().d_max_m and "default_train.scaling.json" in model.scaling_source


def test_eval_train_test_and_cross_validation(tmp_path):
    a, b = synthetic_file(tmp_path / "a.csv", 0), synthetic_file(tmp_path / "b.csv", 1)
    assert cli.main(["eval", "--train", str(a), "--test", str(b), "--json", str(tmp_path / "e.json")]) == 0
    result = json.loads((tmp_path / "e.json").read_text())
    assert result["tp"] + result["tn"] + result["fp"] + result["fn"] == 200
    assert {"precision", "recall", "specificity", "f1", "f1_paper"} <= set(result)
    for grouped in ([], ["--grouped"]):
        assert cli.main(["eval", "--train", str(a), "--model", "svm", *grouped,
                         "--json", str(tmp_path / "cv.json")]) == 0
        assert json.loads((tmp_path / "cv.json").read_text())["folds"] == ("grouped" if grouped else "shuffled")


def test_user_errors_are_one_clear_line(tmp_path, monkeypatch, capsys):
    monkeypatch.setattr(robot_model, "DEFAULT_TRAIN_CSV", tmp_path / "default_train.csv")
    assert cli.main(["eval", "--train", "default"]) == 2
    assert "default synthetic training data" in capsys.readouterr().err
    (tmp_path / "bad.csv").write_text("0,1,1,1,0,0\n0,1,1,1,0,5\n")
    assert cli.main(["train", "--data", str(tmp_path / "bad.csv"), "--out", str(tmp_path / "m.json")]) == 2
    assert "bad.csv, line 2, column 6 (label)" in capsys.readouterr().err
    assert cli.main(["table", "--data", str(tmp_path)]) == 2
    assert "expected the paper's file" in capsys.readouterr().err


def test_paper_table_data_is_complete():
    assert len(PAPER_TABLE1) == 28 and len(PAPER_ROWS) == 28


def test_table_with_grouped_folds_where_sidecars_give_episodes(tmp_path):
    from pipeline.reproduction import reproduce_tables

    for i in range(1, 8):
        synthetic_file(tmp_path / f"{i}-synthetic.csv", seed=i)
    result = reproduce_tables(tmp_path, grouped=True, models=("svm", "knn11"))
    assert len(result.rows) == 14
    assert all(r.folds == "grouped" and "not the paper's protocol" in r.reason for r in result.rows)
    assert len(result.mcnemar_models) == 1 and len(result.mcnemar_feature_sets) == 21


def test_table_reads_every_file_before_fitting_any_model(tmp_path):
    # a bad row in the last file was found after every model had been fitted on the first six
    from pipeline.errors import InputError
    from pipeline.reproduction import reproduce_tables

    for i in range(1, 8):
        synthetic_file(tmp_path / f"{i}-synthetic.csv", seed=i)
    last = tmp_path / "7-synthetic.csv"
    lines = last.read_text().splitlines()
    lines[4] = "0,1,1,x,0,0"
    last.write_text("\n".join(lines) + "\n")
    fitted = []
    with pytest.raises(InputError, match="7-synthetic.csv, line 5"):
        reproduce_tables(tmp_path, models=("svm",), progress=fitted.append)
    assert fitted == []


def test_eval_of_a_model_file_refuses_other_features_rather_than_ignoring_them(tmp_path, capsys):
    data = tmp_path / "d.csv"
    synthetic_file(data, seed=3)
    assert cli.main(["train", "--data", str(data), "--features", "TS+HP+GA+GS", "--out", str(tmp_path / "m.json")]) == 0
    assert cli.main(["eval", "--model", str(tmp_path / "m.json"), "--test", str(data), "--features", "all"]) == 2
    assert "trained on feature set TS+HP+GA+GS" in capsys.readouterr().err
    assert cli.main(["eval", "--model", str(tmp_path / "m.json"), "--test", str(data)]) == 0
