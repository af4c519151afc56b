""" "walk N steps to A" with A behind: the turn toward A on the spot counts toward the N steps.

A person asked to walk four steps to a place behind them turns within those steps: every foot
that comes down at a new place is a step, the turning ones too. The planner turns on the spot
toward A first (``turn_in_place``: each pivot of the guide take lands its stepping foot once),
counts the turn's landings with the project's contact detector (``foot_plants``), and walks
the rest: the start-to-walk when it leaves the gait at least one step of its own, the gait's
cycles, and the closing step onto the standing idle (``standing_ends``). A count the turn and
the walk's ends use up is refused with the fewest steps that turn and still walk there.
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


@dataclass(frozen=True)
class StepsAfterTurn:
    """How a gait's N steps split after a turn on the spot: ``turned`` landings of the turn,
    ``started`` of the start-to-walk (0 without one), the rest the gait's and its closing's."""

    total: int
    turned: int
    started: int

    @property
    def counted(self) -> int:
        """Steps the gait's segment is asked for minus those played before it."""
        return self.total - self.turned - self.started

    def explained(self, closing: int, why: str) -> str:
        """A refusal of the gait's own steps, with where the other steps went."""
        own = self.counted - closing
        return (
            f"turning toward the place on the spot takes {self.turned} of the {self.total} steps"
            + (f", starting to walk {self.started}" if self.started else "")
            + (f" and stopping {closing}" if closing else "")
            + f", which leaves the walk {own}: {why}"
        )


def split_steps(total: int, turned: int, start_strikes: int | None, closing: int) -> StepsAfterTurn:
    """The split of ``total`` steps after a turn of ``turned`` landings, using the start (of
    ``start_strikes`` landings; None: no start model) when it leaves the gait a step.

    Raises
    ------
    ModelError
        fewer steps than the turn, a step of the gait and the closing need (the message says
        how many the turn took and the fewest that reach)
    """
    if start_strikes is not None and total - turned - start_strikes - closing >= MIN_GAIT_STEPS:
        return StepsAfterTurn(total, turned, start_strikes)
    fewest = turned + MIN_GAIT_STEPS + closing
    if total < fewest:
        raise ModelError(
            f"turning toward the place on the spot takes {turned} of the {total} steps"
            + (f" and stopping {closing}" if closing else "")
            + f": at least {fewest} steps turn and still walk there"
        )
    return StepsAfterTurn(total, turned, 0)
