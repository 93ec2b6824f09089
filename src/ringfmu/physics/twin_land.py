"""A two-land oil control ring: both lands on one rigid body, and the twist their films
hold it at.

Seed 002 §3.4 solves the ring's radial balance (Eq. 4, the lands' film and asperity
loads against its spring) and its twist (Eq. 7, their moments about the centroid
against K theta) together, and finds that the two-lip ring "scrapes oil mainly by the
consequent lip" while the other rides deeper in the oil (§5, Fig. 26).  On one body the
lands' minimum films differ by the twist: h_bottom - h_top = p theta (p the pitch of
the lands' centres, theta + inner edge up, which brings the upper land nearer the
liner), so a twist moves load from one land to the other and their films resist it.

The lands solved apart at half the load each are the ring at its *neutral twist*
theta_f = (h_bottom - h_top) / p, where the films put no moment on it beyond their own
centres' (RingLinerLubrication's load_shift3).  A twist theta off it moves dW = S
(theta - theta_f) / p of the load from the bottom land to the top one, a moment -S
(theta - theta_f) about the centroid: RingDynamics takes theta_f and S [N m/m per rad]
and solves the twist implicitly (a moment lagged one step behind a twist it turns by
S / K ~ 5 to 50 would not settle), capped where one land carries the whole load.  The
liner's film is the lands' at theta_f: the load moved by the twist that is left, |theta -
theta_f| S / p, is not in it (in the seed 002 engine at most 0.13' of twist, some 65 N/m
of the 770 N/m each land carries, where the groove reaction passes zero and the ring
tips off its flank).

S is a secant of the pair itself: the leading land's film moved by EPS, toward the
liner or away (the load that takes is its film's), and the trailing land solved again
for the rest of the ring's load on the film the leading one then leaves.  Two films in
series (-dW/dh of each) would not do: a trailing land fed the film the leading one left
sits where its inlet just fills it (the supply equals the flooded flux, so at half the
load each the two films are equal), and when the leading land comes closer it leaves
less oil and the trailing one follows it; the pair twists some six times less than the
series films say.  So S has one value for twists above theta_f (the upper land nearer
the liner) and one for twists below.
"""
from __future__ import annotations

import math
from dataclasses import dataclass

#: relative change of the leading land's film for the secants [-]: some 5 % of its load;
#: on the 3 mm pitch of a car oil ring a twist of some 0.05', finer than seed 002 Fig.
#: 30's +-1'
EPS = 0.02
#: the secants are kept while the sliding speed, the load and the inlet film each stay
#: within this of where they were taken [-]: S goes as some power below 1 of each (a film
#: carries its load at h ~ U^0.5), so within 10 % it changes by less than 5 %
SAME = 0.1
#: the most S a pair that does not twist in a secant gets [N m/m per rad]: rigid against
#: torsional stiffnesses K of 1e2-1e4 (seed 002 Eq. 8)
S_RIGID = 1e9


@dataclass(frozen=True)
class Neutral:
    """The neutral twist theta_f [rad] of one step, the film's moment stiffnesses S for
    twists above and below it [N m/m per rad], and the operating point (sliding speed,
    load, inlet film) the secants were taken at."""

    twist: float
    above: float
    below: float
    point: tuple = ()


def geometric_twist(films: tuple, pitch: float) -> float:
    """The twist the lands' films (top, bottom) [m] put the ring at [rad]."""
    return (films[1] - films[0]) / pitch


def secant(gained: float, d_twist: float, pitch: float) -> float:
    """S from a secant [N m/m per rad]: load moved onto the top land [N/m] and the twist
    that made [rad]; S_RIGID where it made none the right way."""
    if gained == 0.0:
        return 0.0
    return pitch * abs(gained) / max(d_twist * math.copysign(1.0, gained), pitch * abs(gained) / S_RIGID)


def near(point: tuple, other: tuple) -> bool:
    """Whether two operating points are within SAME of each other in every entry (the
    sliding speed with its sign)."""
    return len(point) == len(other) and all(
        abs(a - b) <= SAME * abs(b) for a, b in zip(point, other))


def moment_stiffness(neutral: Neutral | None) -> tuple:
    """S above and below theta_f [N m/m per rad]; 0 without a neutral twist."""
    return (0.0, 0.0) if neutral is None else (neutral.above, neutral.below)
