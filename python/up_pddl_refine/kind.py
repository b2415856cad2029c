"""What ``pddl-refine`` plans, as a UP ``ProblemKind``: exactly the features
on which our planner gives a plan UP's validator accepts or a correct
"unsolvable", checked against UP's example problems by
``tests/test_up_examples.py`` (every example inside this kind must pass,
and the features left out are the ones the planner refuses).

Left out although the planner reads them:
- time (durative actions): the planner plans a durative task only as
  sequential compressions; a task that needs overlapping actions, or
  conditional effects inside a durative action, is refused as unsupported
  (UP's `matchcellar` and `temporal_conditional`), and a ``ProblemKind``
  cannot say "no required concurrency". Forced with ``skip_checks``, the
  engine still plans the temporal problems it can.
- ``BOUNDED_TYPES``: PDDL has no bounded numbers; UP's writer drops the
  bounds and UP's validator checks them, so a plan could cross one.
- ``UNDEFINED_INITIAL_NUMERIC``: the planner follows VAL in starting an
  unset fluent's update from 0, UP calls such a plan invalid."""

from unified_planning.model import ProblemKind

SUPPORTED_KIND = ProblemKind(version=2)
for feature, values in {
    "problem_class": ["ACTION_BASED"],
    "typing": ["FLAT_TYPING", "HIERARCHICAL_TYPING"],
    "fluents_type": ["INT_FLUENTS", "REAL_FLUENTS"],
    "problem_type": ["SIMPLE_NUMERIC_PLANNING", "GENERAL_NUMERIC_PLANNING"],
    "conditions_kind": [
        "NEGATIVE_CONDITIONS",
        "DISJUNCTIVE_CONDITIONS",
        "EQUALITIES",
        "EXISTENTIAL_CONDITIONS",
        "UNIVERSAL_CONDITIONS",
    ],
    "effects_kind": [
        "CONDITIONAL_EFFECTS",
        "INCREASE_EFFECTS",
        "DECREASE_EFFECTS",
        "STATIC_FLUENTS_IN_BOOLEAN_ASSIGNMENTS",
        "STATIC_FLUENTS_IN_NUMERIC_ASSIGNMENTS",
        "FLUENTS_IN_BOOLEAN_ASSIGNMENTS",
        "FLUENTS_IN_NUMERIC_ASSIGNMENTS",
        "FORALL_EFFECTS",
    ],
    "quality_metrics": ["ACTIONS_COST", "PLAN_LENGTH", "FINAL_VALUE"],
    "actions_cost_kind": [
        "STATIC_FLUENTS_IN_ACTIONS_COST",
        "FLUENTS_IN_ACTIONS_COST",
        "INT_NUMBERS_IN_ACTIONS_COST",
        "REAL_NUMBERS_IN_ACTIONS_COST",
    ],
    "constraints_kind": ["TRAJECTORY_CONSTRAINTS", "STATE_INVARIANTS"],
}.items():
    setter = getattr(SUPPORTED_KIND, f"set_{feature}")
    for value in values:
        setter(value)
