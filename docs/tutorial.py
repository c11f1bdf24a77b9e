# ---
# jupyter:
#   jupytext:
#     formats: ipynb,py:percent
#     text_representation:
#       extension: .py
#       format_name: percent
#       format_version: '1.3'
#       jupytext_version: 1.19.8
#   kernelspec:
#     display_name: Python 3
#     language: python
#     name: python3
# ---

# %% [markdown]
# # Is this touch intentional? A walk through the method
#
# A Baxter robot wears 46 binary touch pads and has an RGB-D camera above its head. At every
# camera frame it decides whether the person touching it *means* it (Wong, Vergez and Suleiman,
# IEEE T-ASE). If the touch is intentional, the arm is soft and follows the hand; if not (the
# person looks away while pushing, or bumps into the arm), the arm stiffens.
#
# This notebook walks the method step by step:
#
# 1. the features of a few frames: hand-pad distances, gaze angles to points of interest;
# 2. **gamma-gating** on one example;
# 3. the **kNN-11** classifier and the neighbours behind one decision;
# 4. the paper's "recall", which is really **specificity**;
# 5. the **1 s smoothing** that hides a quick glance;
# 6. a short **simulated case** with the safety stop on and off: its timeline and a video frame;
# 7. exercises.
#
# Every cell is short. Run them in order (the simulation cell takes about 10 s).
#
# This notebook is generated from `docs/tutorial.py` (jupytext); edit that file, not the `.ipynb`.

# %%
import math
import os
import tempfile
from pathlib import Path

import matplotlib.pyplot as plt
import numpy as np
from IPython.display import Image, display

OUT = Path(tempfile.mkdtemp(prefix="phri-tutorial-"))  # plots and files of this run

# %% [markdown]
# ## 0. Which data?
#
# The paper released its recordings as CSV files, one frame per line:
# `TS, HP, GA, GS, HS, label` (touch, hand distance, gaze angle, gaze speed, hand speed, and
# 1 = intentional). They carry no licence, so this project never ships them. If the environment
# variable `PHRI_WONG2023` points to the folder that holds their `datasets/`, we use file 1 (all
# five features); otherwise we use the synthetic data the simulator made, committed in `demo/data/`.

# %%
from demo.classifier import DEFAULT_TRAIN_CSV
from pipeline.datasets import read_dataset
from pipeline.paper_results import PAPER_FILE_NAMES

paper_dir = os.environ.get("PHRI_WONG2023")
paper_csv = Path(paper_dir or ".") / "datasets" / PAPER_FILE_NAMES[1]
if paper_dir and paper_csv.is_file():
    DATA, USING_PAPER = paper_csv, True
else:
    if paper_dir:
        print(f"PHRI_WONG2023 is set, but {paper_csv} is missing: falling back")
    DATA, USING_PAPER = DEFAULT_TRAIN_CSV, False

data = read_dataset(DATA, sidecar=False)
source = "the paper's real data" if USING_PAPER else "the committed synthetic data"
print(f"Using {source}: {DATA.name}, {len(data)} frames, {data.y.sum()} intentional")

# %% [markdown]
# ## 1. The features of a frame
#
# The method looks at three things: **where the touch is** (which pads read a touch), **where
# the hands are** (from the camera's skeleton), and **where the person looks** (a gaze arrow in
# the image). From them it computes, per frame:
#
# - `d_hj`: distance from hand h to pad j, divided by a maximum, **but only if pad j is
#   touched** (gamma_j = 1). An untouched pad gets 1, "as far as it gets". This is gamma-gating.
# - `alpha_i`: angle between the gaze arrow and the direction to point of interest i (tool tip,
#   screen, workpiece, each hand), measured in the image, divided by a maximum.
# - speeds: how fast those change, over at least 0.2 s (a frame's speed is taken against the frame
#   0.2 s or more before it, so the rate of the pipeline does not change them).
#
# The classifier reads five numbers: `gamma'` (any pad touched), `d'` (the smallest
# distance), `alpha'` (the smallest angle), and the speeds `d_dot'` and `alpha_dot'`.
#
# Let us build five frames by hand: a forearm with six pads, the right hand reaching for pad 3
# and touching it in frames 3 and 4. The person watches the right hand, then looks away.

# %%
from pipeline.datasets import scaling_path
from pipeline.observation import Observation
from pipeline.scaling import FeatureScaling

SCALING = FeatureScaling.load(scaling_path(DEFAULT_TRAIN_CSV))  # the robot's scaling constants
print(SCALING)

pads = np.array([[0.45 + 0.1 * j, -0.40, 1.00] for j in range(6)])  # metres
left_hand = np.array([0.95, -0.05, 0.95])  # hanging by the person's side
right_hand = np.array([[0.95, -0.15, 1.05], [0.86, -0.26, 1.03], [0.78, -0.34, 1.01],
                       [0.75, -0.39, 1.00], [0.75, -0.39, 1.00]])
touched_pad = [None, None, None, 3, 3]

head = np.array([300.0, 120.0])  # head centroid H in the image (pixels)
pois = {"tool_tip": (250, 300), "screen": (520, 80), "workpiece": (200, 390)}
left_px = (390, 330)
right_px = [(400, 300), (350, 300), (310, 300), (290, 305), (290, 305)]
gaze = [right_px[0], right_px[1], right_px[2], right_px[3], (120, 60)]  # G; frame 4 looks away

frames = []
for k in range(5):
    touch = np.zeros(len(pads))
    if touched_pad[k] is not None:
        touch[touched_pad[k]] = 1.0
    frames.append(Observation(
        t=0.25 * k, touch=touch, sensor_positions=pads, hand_left=left_hand, hand_right=right_hand[k],
        head_px=head, gaze_px=gaze[k],
        poi_px={**pois, "left_hand": left_px, "right_hand": right_px[k]}))

# %% [markdown]
# Now the feature extractor, frame by frame. It keeps the previous frame to compute speeds.

# %%
from pipeline.features import FeatureConfig, FeatureExtractor

extractor = FeatureExtractor(SCALING, FeatureConfig(compute_full=True))
features = [extractor.update(obs) for obs in frames]
print(" t (s)  gamma'   d'    d_dot'  alpha'  alpha_dot'   d (m)  alpha (deg)")
for f in features:
    g, d, dd, a, ad = f.reduced
    print(f"{f.t:5.2f}  {g:5.0f}  {d:6.3f}  {dd:6.3f}  {a:6.3f}  {ad:8.3f}   {f.d_m:6.3f}  {math.degrees(f.alpha_rad):7.1f}")

# %% [markdown]
# Before the touch, `d'` is 1 and the distance in metres is `inf`: no pad is touched, so no
# distance counts. In frame 3 the hand is on pad 3 and `d'` drops to nearly 0; its speed
# `d_dot'` is not that jump from 1 but the hand's own speed toward the pad it touches (the speed
# of the hand-pad pair that gives `d'`), so a touch does not start at full speed. Watching the
# reaching hand only counts once it touches (frame 3, `alpha'` near 0); before that, the smallest
# angle is to another point of interest. In frame 4 the person looks away: `alpha'` jumps, and so
# does its speed.
#
# A picture of frames 3 and 4: the arm seen from above, and the image plane with the gaze.

# %%
fig, (top, image) = plt.subplots(1, 2, figsize=(11, 4))
top.scatter(pads[:, 0], pads[:, 1], s=120, c=["tab:red" if j == 3 else "0.6" for j in range(6)], marker="s")
for j, p in enumerate(pads):
    top.annotate(f"pad {j}", p[:2], xytext=(0, 9), textcoords="offset points", ha="center", fontsize=8)
top.plot(right_hand[:, 0], right_hand[:, 1], "o-", color="tab:blue", label="right hand, frames 0-4")
top.plot(*left_hand[:2], "o", color="tab:green", label="left hand")
top.set(title="Top view (m): pad 3 touched in frames 3, 4", xlabel="x (m)", ylabel="y (m)", aspect="equal")
top.legend(fontsize=8, loc="upper left")

for k, colour in ((3, "tab:blue"), (4, "tab:red")):
    image.annotate("", xy=gaze[k], xytext=head, arrowprops=dict(arrowstyle="->", color=colour, lw=2))
    image.plot([], [], color=colour, lw=2, label=f"gaze, frame {k}")
for name, p in {**pois, "left_hand": left_px, "right_hand": right_px[3]}.items():
    image.plot(*p, "ko", ms=4)
    offset = (6, -12) if name == "right_hand" else (5, 4)  # keep clear of the tool tip's label
    image.annotate(name, p, xytext=offset, textcoords="offset points", fontsize=8)
image.plot(*head, "s", color="tab:orange", label="head H")
image.set(title="Image plane (pixels)", xlim=(0, 640), ylim=(480, 0), aspect="equal")
image.legend(fontsize=8, loc="lower right")
plt.show()

# %% [markdown]
# ## 2. Gamma-gating on one example
#
# In frame 3 the right hand touches pad 3, and the left hand hangs by the body. The full
# per-pad vector (for plots and the paper's "full" comparison) holds `d_Lj` and `d_Rj` for
# every pad. With gating, only the touched pad carries a distance: the far, untouched pads do
# not matter, whatever the hands do near them. Without gating (the paper's HP-only ablation)
# every pad counts, and a hand that merely passes near the arm looks like a touch.

# %%
from pipeline.features import full_feature_names

names = full_feature_names(len(pads))
gated = dict(zip(names, features[3].full))
ungated_extractor = FeatureExtractor(SCALING, FeatureConfig(gating=False, compute_full=True))
ungated = dict(zip(names, [ungated_extractor.update(obs) for obs in frames][3].full))

fig, axes = plt.subplots(1, 2, figsize=(11, 3), sharey=True)
x = np.arange(len(pads))
for ax, values, title in ((axes[0], gated, "with gamma-gating"), (axes[1], ungated, "without gating")):
    ax.bar(x - 0.2, [values[f"d_L[{j}]"] for j in x], 0.4, label="left hand  d_Lj")
    ax.bar(x + 0.2, [values[f"d_R[{j}]"] for j in x], 0.4, label="right hand d_Rj")
    ax.set(title=f"Frame 3, {title}", xlabel="pad j", xticks=x)
axes[0].set_ylabel("scaled distance")
axes[1].legend(fontsize=8)
plt.show()
print("gaze angle to the left hand (gated off: that hand is not the nearer one to a touched pad):",
      gated["alpha[left_hand]"])
print("gaze angle to the right hand (it touches):", round(gated["alpha[right_hand]"], 3))

# %% [markdown]
# ## 3. kNN-11: the neighbours behind one decision
#
# The robot's classifier is k-nearest-neighbours with k = 11, weighted by 1 / distance: find
# the 11 training frames whose five features are closest to this frame, and let each vote for
# its label with weight 1 / distance. The project's `FastKNN` gives exactly what
# scikit-learn's `KNeighborsClassifier(11, weights="distance")` gives, in one numpy pass.
#
# We hold out one touched frame of the data, train on the rest, and look at its neighbours.

# %%
from sklearn.neighbors import KNeighborsClassifier

from pipeline.feature_sets import DATASET_COLUMNS
from pipeline.knn import FastKNN

X, y = data.X, data.y
touch_rows = np.flatnonzero(X[:, 0] == 1)
query = touch_rows[len(touch_rows) // 3]  # one touched frame
train = np.delete(np.arange(len(y)), query)

knn = FastKNN(11).fit(X[train], y[train])
reference = KNeighborsClassifier(11, weights="distance").fit(X[train], y[train])
dist, idx = reference.kneighbors(X[query][None, :])
dist, labels = dist[0], y[train][idx[0]]

print("frame", query, dict(zip(DATASET_COLUMNS, X[query].round(3).tolist())), "true label", y[query])
# weights 1 / distance; a neighbour at distance 0 (an identical frame) outvotes all others
weights = (dist == 0).astype(float) if (dist == 0).any() else 1 / dist
print("  row  distance  weight  label")
for row, d, w, label in zip(train[idx[0]], dist, weights, labels):
    print(f"{row:5d}  {d:8.4f}  {w:6.1f}  {label}")
votes = {c: round(float(weights[labels == c].sum()), 1) for c in (0, 1)}
print("votes:", votes,
      "-> FastKNN says", knn.predict_one(X[query]), "| scikit-learn says", reference.predict(X[query][None, :])[0])

# %% [markdown]
# The vote lives in five dimensions; a plot can show two. Here are the touched training frames
# in the plane (hand distance d', gaze angle alpha'), the held-out frame (star) and its 11
# neighbours (circled).

# %%
hp, ga = DATASET_COLUMNS.index("HP"), DATASET_COLUMNS.index("GA")
touched_train = train[X[train, 0] == 1]
fig, ax = plt.subplots(figsize=(6, 4.5))
for label, colour, text in ((0, "tab:red", "unintentional"), (1, "tab:green", "intentional")):
    rows = touched_train[y[touched_train] == label]
    ax.scatter(X[rows, hp], X[rows, ga], s=6, color=colour, alpha=0.35, label=text)
neighbours = train[idx[0]]
ax.scatter(X[neighbours, hp], X[neighbours, ga], s=80, facecolors="none", edgecolors="k", label="11 neighbours")
ax.plot(X[query, hp], X[query, ga], "*", color="gold", ms=16, mec="k", label="held-out frame")
ax.set(xlabel="d' (hand distance)", ylabel="alpha' (gaze angle)", title=f"Touched frames of {source}")
ax.legend(fontsize=8)
plt.show()

# %% [markdown]
# ## 4. The paper's "recall" is specificity
#
# The paper evaluates with 5-fold cross-validation on shuffled frames (`numpy.random.seed(0)`,
# then `cross_val_predict(model, X, y, cv=5)`). Each frame is predicted by a model that did not
# see it. The confusion matrix counts the four outcomes; positive = intentional.
#
# - **precision** = TP / (TP + FP): of the frames called intentional, how many were;
# - **recall** = TP / (TP + FN): of the intentional frames, how many were found;
# - **specificity** = TN / (TN + FP): of the unintentional frames, how many were caught.
#
# The column the paper prints as "recall" equals TN / (TN + FP): it is the specificity. For a
# safety stop, specificity is the number that matters most (an unintentional touch the robot
# follows is the dangerous error), but it is not recall.

# %%
from pipeline.evaluation import confusion, cross_validated_predictions, paper_shuffle_order
from pipeline.models import make_classifier
from pipeline.paper_results import PAPER_ROWS

order = paper_shuffle_order(len(y))
Xs, ys = X[order], y[order]
predicted = cross_validated_predictions(make_classifier("knn11"), Xs, ys)
counts = confusion(ys, predicted)

fig, ax = plt.subplots(figsize=(4, 3.5))
grid = np.array([[counts.tn, counts.fp], [counts.fn, counts.tp]])
ax.imshow(grid, cmap="Blues")
for (i, j), text in zip([(0, 0), (0, 1), (1, 0), (1, 1)], ("TN", "FP", "FN", "TP")):
    ax.text(j, i, f"{text}\n{grid[i, j]}", ha="center", va="center", fontsize=12,
            color="white" if grid[i, j] > grid.max() / 2 else "black")
ax.set(xticks=[0, 1], yticks=[0, 1], xticklabels=["unintentional", "intentional"],
       yticklabels=["unintentional", "intentional"], xlabel="predicted", ylabel="true",
       title="kNN-11, 5-fold predictions")
plt.show()
for name in ("precision", "specificity", "recall", "f1_paper", "f1"):
    print(f"{name:12s} {getattr(counts, name):.4f}")

# %% [markdown]
# `f1_paper` is the harmonic mean of precision and specificity, what the paper prints as F1;
# `f1` is the usual one, with recall. With the paper's data the counts can be set beside its
# Table I (kNN-11 on file 1 lands a frame or two away from the paper's counts: see the README,
# "The method and the paper's numbers").

# %%
if USING_PAPER:
    row = PAPER_ROWS["knn11", 1]
    print(f"paper: TP {row.tp}, TN {row.tn}, FP {row.fp}, FN {row.fn}; printed 'recall' {row.recall_printed} %")
    print(f"here:  TP {counts.tp}, TN {counts.tn}, FP {counts.fp}, FN {counts.fn}; "
          f"specificity {100 * counts.specificity:.2f} %, true recall {100 * counts.recall:.2f} %")
else:
    print("Synthetic data: no published numbers to compare with. Set PHRI_WONG2023 to see the paper's.")

# %% [markdown]
# ## 5. The 1 s smoothing hides a glance
#
# The classifier decides every frame on its own, so a glance at the screen while guiding the
# arm gives a few "unintentional" frames, and the arm would jerk stiff. The robot therefore
# averages the 0/1 outputs over the last second and calls the touch intentional when the mean
# is above 0.5. The price: a real change (the person looks away for good) is seen about half a
# second late.
#
# Below, raw outputs at 10 frames per second: intentional guidance from 1 s, a 0.3 s glance
# at 3 s, and a real distraction from 6 s.

# %%
from pipeline.smoothing import smooth_series

t = np.round(np.arange(0, 8, 0.1), 2)
raw = ((t >= 1) & (t < 6) & ~((t >= 3) & (t < 3.3))).astype(int)
means, decisions = smooth_series(t, raw)

fig, ax = plt.subplots(figsize=(9, 3))
ax.step(t, raw, where="post", color="0.4", label="raw classifier output")
ax.plot(t, means, color="tab:blue", lw=2, label="mean over the last 1 s")
ax.step(t, np.array(decisions) * 1.0, where="post", color="tab:green", ls="--", label="decision")
ax.axhline(0.5, color="tab:red", ls=":", label="threshold 0.5")
ax.axvspan(3, 3.3, color="tab:orange", alpha=0.2, label="glance")
ax.set(xlabel="time (s)", ylim=(-0.1, 1.1))
ax.legend(fontsize=8, loc="upper right")
plt.show()
glance = (t >= 3) & (t < 3.5)
after = t[(t >= 6) & ~np.array(decisions)][0]
print("intentional all through the glance:", bool(np.all(np.array(decisions)[glance])))
print("unintentional again", round(after - 6, 2), "s after the distraction")

# %% [markdown]
# Two fail-safe details of this project's smoother: at the very start, the window's missing
# history counts as "unintentional" (no single first frame can make the arm soft), and a mean of
# exactly 0.5 is doubt, which keeps the arm stiff.
#
# ## 6. A short simulated case, safety stop on and off
#
# Now the whole chain in the PyBullet cell: a scripted person beside the robot grasps its wrist,
# guides the tool along the workpiece while watching it (with one quick glance), then looks away
# while still pushing toward the workpiece (mark D), and looks back (E) to lift the tool.
#
# - **Case 1, safety stop on**: the arm is soft only while a pad is touched *and* the smoothed
#   output says intentional.
# - **Case 2, safety stop off**: the arm is soft whenever a pad is touched.
#
# The robot's model is kNN-11 trained on the committed synthetic data: its features are scaled
# with the constants fitted on that data, which the simulation uses too.

# %%
from demo.scenarios import Scenario
from demo.script import Script


def tutorial_script(seed: int) -> Script:
    return (Script(seed)
            .at(0.0).stand_at((1.2, -0.3), yaw=math.radians(-171)).look_at("tool_tip").mark("A")
            .at(0.4).reach("right", "right_wrist", duration=1.1)
            .at(1.6).grasp("right").mark("B")
            .at(1.9).look_at("workpiece").guide("right", velocity=(0.012, 0.0, 0.0), duration=2.3).mark("C")
            .at(3.0).glance("tool_tip", duration=0.35)
            .at(4.2).look_away(1.0).guide("right", toward="workpiece", speed=0.05, duration=2.7).mark("D")
            .at(6.9).look_at("workpiece").guide("right", velocity=(-0.01, 0.0, 0.035), duration=1.2).mark("E")
            .at(8.1).release("right")
            .end_at(8.5))


SCENARIO = Scenario("tutorial", "Tutorial: guide, look away, look back", tutorial_script, build="female_p50")
print(SCENARIO.script(0).events())

# %% [markdown]
# `CellEnv` runs one case as a Gymnasium-style loop: every `step()` is one pipeline frame
# (10 per second). We attach a `CaseVideo`, the same renderer the demo's videos use, at one frame
# per second, and keep its frames in memory.

# %%
from demo.case import CaseConfig
from demo.classifier import FullFeatureClassifier, train_robot_model
from demo.env import CellEnv
from demo.recording.case_video import CaseVideo, VideoConfig
from demo.safety import CASES

model = train_robot_model()  # kNN-11 on demo/data/default_train.csv
full = FullFeatureClassifier.load()  # the full-feature classifier, recorded beside it for the plot
video_config = VideoConfig(fps=1.0)


def video_into(frames: list):
    """What CellEnv calls to make the case's video: a CaseVideo that appends its frames to a list."""
    return lambda env: CaseVideo(env.world, video_config, frames.append, env.events)


runs = {}
for case in CASES:
    video_frames = []
    config = CaseConfig(case=case, video=video_config, progress=False)
    with CellEnv(SCENARIO, config, model, full, video=video_into(video_frames)) as env:
        env.reset()
        records, terminated = [], False
        while not terminated:
            _, _, terminated, _, info = env.step()
            records.append(info["record"])
        runs[case] = dict(records=records, frames=video_frames, events=env.events,
                          contacts=list(env.world.tool_contacts))
    print(f"{case.label}: {len(records)} frames, {len(video_frames)} video frames")

# %% [markdown]
# What happened, in the numbers the demo writes to `summary.json`:

# %%
from demo.recording.metrics import distracted_guidance_summary
from demo.recording.report_page import format_value

events = runs[CASES[0]]["events"]
summaries = {case: distracted_guidance_summary(
    run["records"], distraction_onset_s=events["D"], attention_return_s=events["E"],
    tool_contacts=run["contacts"], wall_s=0.0, sim_s=SCENARIO.script(0).duration) for case, run in runs.items()}
keys = ("tool_workpiece_contact", "first_contact_s", "stiff_after_s", "regain_after_s",
        "ee_travel_during_distraction_m", "raw_flips_hidden", "frame_accuracy")
print(f"{'':32s}" + "".join(f"{case.label:>26s}" for case in CASES))
for key in keys:
    print(f"{key:32s}" + "".join(f"{format_value(key, summaries[case][key]):>26s}" for case in CASES))

# %% [markdown]
# The smoothed decision is (nearly) the same in both cases: the person does the same thing. What
# differs is what the arm does with it. With the safety stop on, the arm stiffens soon after D
# and the tool travels a few centimetres; with it off, the arm follows the push.
#
# The timeline (like the paper's Fig. 7b): features, force, tool position and speed, raw and
# smoothed output; green bands are the periods the script calls intentional, grey strips the
# stiff arm. Look at the force in Case 1 after D: the person pushes on an arm that resists. (The
# short burst of tool speed just after the hand lets go, at about 8.2 s in both cases, is not
# part of the method: the shipped scenarios show it at their release too.)

# %%
from demo.recording.timeline import plot_timeline

png = plot_timeline(runs[CASES[0]]["records"], runs[CASES[1]]["records"], events,
                    OUT / "timeline.png", SCENARIO.title, dpi=70)
display(Image(filename=str(png)))

# %% [markdown]
# And one frame of each case's video at t = 6 s, about two seconds after the person looked away: the
# third-person view with the overhead camera's image inset (keypoints in green, the gaze arrow
# in red), the decision top-left.

# %%
second = 6
fig, axes = plt.subplots(1, 2, figsize=(12, 4.6))
for ax, case in zip(axes, CASES):
    ax.imshow(runs[case]["frames"][second])
    ax.set_title(f"{case.label}, t = {second} s")
    ax.axis("off")
plt.tight_layout()
plt.show()

# %% [markdown]
# ## 7. Exercises
#
# 1. **Gating off.** In section 1, build the extractor with `FeatureConfig(gating=False)` and
#    print the features again. Which frames change, and why would a hand that passes near the
#    arm now look like a touch?
#    *Hint:* compare `d'` in frames 0-2 with and without gating.
# 2. **Another k.** Repeat section 4 with `make_classifier("knn51")` (or `FastKNN(51)`). How do
#    specificity and true recall move?
#    *Hint:* more neighbours vote; the rare class (intentional) needs more of its own nearby.
# 3. **Window length.** In section 5, call `smooth_series(t, raw, SmoothingConfig(window_s=0.5))`
#    and then `2.0` (`from pipeline.smoothing import SmoothingConfig`). Which window still hides
#    the glance, and what does each cost at the distraction?
#    *Hint:* measure the delay after 6 s as the last line of that cell does.
# 4. **A longer glance.** In the scenario, make the glance at 3.0 s last 0.8 s and run the case
#    again. Does the arm stiffen during it in Case 1?
#    *Hint:* look at the `raw_flips_hidden` line and the stiff strip of the timeline.
# 5. **Your own policy.** `env.step(compliant=...)` lets you decide the arm yourself. Write a
#    rule from `info["estimate"]` (for example: compliant while the raw output was 1 in each of the
#    last three frames) and compare its `reward` sum with the robot's policy.
#    *Hint:* `reward` is 1 when the arm is compliant exactly while the touch is intentional.
# 6. **The paper's data on the robot.** With `PHRI_WONG2023` set, train the robot on it with
#    `train_robot_model(DATA)` and run the simulated case again. What changes, and why might a
#    model trained on real recordings struggle in the simulation?
#    *Hint:* the paper did not publish its scaling constants; see `demo/classifier.py`.
