"""Anthropometric body builds for the avatar, from about the 5th to the 95th percentile adult.

Every segment length is a fixed fraction of stature (Drillis and Contini's proportions, as
tabulated in Winter, *Biomechanics and Motor Control of Human Movement*), so a build is scaled
consistently by one number. Girths (radii, widths, depths) scale with stature too, corrected by
the build's Rohrer index (mass / stature^3) relative to the median man's, so a heavier build of
the same height is wider but not taller. Segment masses are Winter's fractions of body mass.

The presets' statures and masses approximate the ANSUR II (2012) US Army survey percentiles.
"""
from __future__ import annotations

import math
from dataclasses import dataclass


@dataclass(frozen=True)
class BodyBuild:
    """A person's size: name, stature (m, floor to top of head) and body mass (kg)."""

    name: str
    stature_m: float
    mass_kg: float

    def __post_init__(self) -> None:
        if not 1.2 <= self.stature_m <= 2.2:
            raise ValueError(f"BodyBuild {self.name!r}: stature_m={self.stature_m} is outside 1.2-2.2 m")
        if not 30.0 <= self.mass_kg <= 200.0:
            raise ValueError(f"BodyBuild {self.name!r}: mass_kg={self.mass_kg} is outside 30-200 kg")


BUILDS: dict[str, BodyBuild] = {
    b.name: b
    for b in (
        BodyBuild("female_p05", 1.52, 52.0),
        BodyBuild("female_p50", 1.63, 66.0),
        BodyBuild("male_p05", 1.64, 64.0),
        BodyBuild("female_p95", 1.74, 86.0),
        BodyBuild("male_p50", 1.76, 84.0),
        BodyBuild("male_p95", 1.88, 108.0),
    )
}
DEFAULT_BUILD = "male_p50"

# The median man's Rohrer index: girths of other builds are scaled relative to it.
_REFERENCE_ROHRER = BUILDS["male_p50"].mass_kg / BUILDS["male_p50"].stature_m ** 3


def get_build(build: str | BodyBuild) -> BodyBuild:
    """A preset by name (see ``BUILDS``), or a custom ``BodyBuild`` passed through."""
    if isinstance(build, BodyBuild):
        return build
    try:
        return BUILDS[build]
    except KeyError:
        raise ValueError(f"unknown body build {build!r}; choose one of {sorted(BUILDS)}") from None


@dataclass(frozen=True)
class BodyDimensions:
    """Joint heights, segment lengths, girths (m) and segment masses (kg) of one build.

    Heights are above the floor for an upright stance; lateral offsets are from the midline.
    """

    stature: float
    # heights of joint centres and landmarks above the floor
    hip_height: float
    shoulder_height: float
    neck_base_height: float
    head_pitch_height: float
    head_centre_height: float
    # lengths
    upper_arm: float
    forearm: float
    hand: float
    thigh: float
    shank: float
    ankle_height: float
    foot_length: float
    # lateral offsets from the midline
    shoulder_half_width: float
    hip_half_width: float
    # girths
    head_radius: float
    neck_radius: float
    torso_half_width: float
    torso_half_depth: float
    pelvis_half_width: float
    pelvis_half_depth: float
    upper_arm_radius: float
    forearm_radius: float
    hand_radius: float
    thigh_radius: float
    shank_radius: float
    foot_half_width: float
    # masses
    mass_head: float
    mass_torso: float
    mass_pelvis: float
    mass_upper_arm: float
    mass_forearm: float
    mass_hand: float
    mass_thigh: float
    mass_shank: float
    mass_foot: float

    @property
    def pelvis_top_height(self) -> float:
        return self.hip_height + 0.06 * self.stature

    @property
    def total_mass(self) -> float:
        return (self.mass_head + self.mass_torso + self.mass_pelvis
                + 2 * (self.mass_upper_arm + self.mass_forearm + self.mass_hand
                       + self.mass_thigh + self.mass_shank + self.mass_foot))

    @classmethod
    def from_build(cls, build: str | BodyBuild) -> "BodyDimensions":
        b = get_build(build)
        h, m = b.stature_m, b.mass_kg
        girth = h * math.sqrt((m / h ** 3) / _REFERENCE_ROHRER)
        return cls(
            stature=h,
            hip_height=0.530 * h,
            shoulder_height=0.818 * h,
            neck_base_height=0.830 * h,
            head_pitch_height=0.880 * h,
            head_centre_height=0.935 * h,
            upper_arm=0.186 * h,
            forearm=0.146 * h,
            hand=0.108 * h,
            thigh=0.245 * h,
            shank=0.246 * h,
            ankle_height=0.039 * h,
            foot_length=0.152 * h,
            shoulder_half_width=0.1295 * h,
            hip_half_width=0.055 * h,
            head_radius=0.0445 * h,
            neck_radius=0.028 * girth,
            torso_half_width=0.095 * girth,
            torso_half_depth=0.060 * girth,
            pelvis_half_width=0.095 * girth,
            pelvis_half_depth=0.062 * girth,
            upper_arm_radius=0.024 * girth,
            forearm_radius=0.019 * girth,
            hand_radius=0.016 * girth,
            thigh_radius=0.037 * girth,
            shank_radius=0.026 * girth,
            foot_half_width=0.025 * girth,
            mass_head=0.081 * m,
            mass_torso=0.355 * m,
            mass_pelvis=0.142 * m,
            mass_upper_arm=0.028 * m,
            mass_forearm=0.016 * m,
            mass_hand=0.006 * m,
            mass_thigh=0.100 * m,
            mass_shank=0.0465 * m,
            mass_foot=0.0145 * m,
        )
