"""``up_pddl_refine``: pddl-refine as a unified-planning engine, registered
as ``pddl-refine`` in UP's global environment when this package is imported
(UP lists no entry points; ``register`` adds it to another environment).

>>> import up_pddl_refine  # doctest: +SKIP
>>> from unified_planning.shortcuts import OneshotPlanner  # doctest: +SKIP
>>> with OneshotPlanner(name="pddl-refine") as planner:  # doctest: +SKIP
...     result = planner.solve(problem)
"""

from typing import Optional

import unified_planning as up

from .engine import NAME, PddlRefineEngine
from .kind import SUPPORTED_KIND

__all__ = ["NAME", "PddlRefineEngine", "SUPPORTED_KIND", "register"]


def register(environment: Optional["up.environment.Environment"] = None) -> None:
    """Adds the engine to ``environment``'s factory (the global one by
    default); a second call changes nothing."""
    env = environment or up.environment.get_environment()
    if NAME not in env.factory.engines:
        env.factory.add_engine(NAME, __name__, "PddlRefineEngine")


register()
