""" "walk N steps to A" with A behind: the turn toward A counts toward the N steps.

A person asked to walk four steps to a place behind them turns within those steps: every foot
that comes down at a new place is a step, the turning ones too. With the set's start-to-walk
the start itself turns toward A as it steps off (``turning_start``: a pivot on the ball of the
standing foot) and its two landings are the first steps; without one, or where that does not
play (too near, or the walk after it out of reach), the character turns on the spot toward A
first (``turn_in_place``: each pivot of the guide take lands its stepping
foot once) and the planner counts the turn's landings with the project's contact detector
(``foot_plants``). The walk plays the rest: the gait's cycles and the closing step onto the
standing idle (``standing_ends``). A count the turn and the walk's ends use up is refused
with the fewest steps that turn and still walk there.
"""

from __future__ import annotations

from dataclasses import dataclass

from motionmodel.analysis.contacts import detect_contacts
from motionmodel.analysis.keyframes import foot_plants
from motionmodel.core.motion import Motion
from motionmodel.errors import ModelError

MIN_GAIT_STEPS = 1
"""Steps the gait itself must play between the turn (and the start) and the closing step."""


def turn_landings(motion: Motion, begin: int) -> int:
    """Foot landings from frame ``begin`` on (the turn just played): the project's contact
    detector's plants, as the steps of the whole output are counted."""
    return len(foot_plants(detect_contacts(motion[begin:])))


def _where_steps_go(total: int, turned: int, started: int, closing: int, start_turns: bool) -> str:
    """Words for where ``total`` steps went before the gait's own: "turning toward the place
    on the spot takes 4 of the 8 steps, starting to walk 2 and stopping 1"."""
    spent = [(turned, "turning toward the place on the spot")]
    spent.append(
        (started, "starting to walk, turning toward the place," if start_turns else "starting to walk")
    )
    spent.append((closing, "stopping"))
    parts = [(n, what) for n, what in spent if n]
    if not parts:
        return f"the walk has {total} steps"
    (n, what), rest = parts[0], [f"{what} {k}" for k, what in parts[1:]]
    head = f"{what} takes {n} of the {total} steps"
    return head if not rest else head + (", " if len(rest) > 1 else " and ") + " and ".join(rest)


@dataclass(frozen=True)
class StepsAfterTurn:
    """How a gait's N steps split after a turn: ``turned`` landings of the turn on the spot,
    ``started`` of the start-to-walk (0 without one), the rest the gait's and its closing's;
    ``start_turns`` when the start itself turns toward the place."""

    total: int
    turned: int
    started: int
    start_turns: bool = False

    @property
    def counted(self) -> int:
        """Steps the gait's segment is asked for minus those played before it."""
        return self.total - self.turned - self.started

    def explained(self, closing: int, why: str) -> str:
        """A refusal of the gait's own steps, with where the other steps went."""
        spent = _where_steps_go(self.total, self.turned, self.started, closing, self.start_turns)
        return f"{spent}, which leaves the walk {self.counted - closing}: {why}"


def split_steps(
    total: int, turned: int, start_strikes: int | None, closing: int, *, start_turns: bool = False
) -> StepsAfterTurn:
    """The split of ``total`` steps after a turn of ``turned`` landings, using the start (of
    ``start_strikes`` landings; None: no start model) when it leaves the gait a step, and
    always when ``start_turns`` (the start turns toward the place: the gait cannot).

    Raises
    ------
    ModelError
        fewer steps than the turn, the start where it must play, a step of the gait and the
        closing need (the message says where the steps go and the fewest that reach)
    """
    if start_turns and start_strikes is None:
        raise ModelError("a start that turns toward the place needs the gait's start model")
    if start_strikes is not None and total - turned - start_strikes - closing >= MIN_GAIT_STEPS:
        return StepsAfterTurn(total, turned, start_strikes, start_turns)
    started = start_strikes if start_turns and start_strikes is not None else 0
    fewest = turned + started + MIN_GAIT_STEPS + closing
    if total < fewest:
        spent = _where_steps_go(total, turned, started, closing, start_turns)
        raise ModelError(f"{spent}: at least {fewest} steps turn and still walk there")
    return StepsAfterTurn(total, turned, 0)
