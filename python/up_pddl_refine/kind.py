"""What ``pddl-refine`` plans, as a UP ``ProblemKind``: exactly the features
on which our planner gives a plan UP's validator accepts or a correct
"unsolvable", checked against UP's example problems by
``tests/test_up_examples.py`` (every example inside this kind must pass,
and the features left out are the ones the planner refuses).

Time (durative actions, timed initial literals) is declared only in the
combinations UP's temporal examples showed to pass (``TEMPORAL_KIND``, which
``supports`` checks a temporal kind against; a ``ProblemKind`` alone cannot
say "this feature, but not with that one"): durations of int, real or static
fluent values, negative, disjunctive and equality conditions, simple numeric
fluents, timed effects on facts. Each such example's plan is judged by UP's
own time-triggered validator. Left out of it:
- conditional effects in a temporal task (UP's ``temporal_conditional``: the
  planner refuses a ``when`` inside a durative action);
- timed effects on numeric fluents (``basic_numeric_with_timed_effect``: UP
  writes them as timed initial fluents, which PDDL 2.2 and our parser lack);
- continuous effects, intermediate conditions and effects, timed goals
  (PDDL+ or not PDDL at all: the planner or UP's writer refuses them);
- everything no temporal example has (trajectory constraints, hierarchical
  typing, fluents in durations, ...), as unproven.

Left out although the planner reads them:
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


# The temporal combinations that pass (see the module's doc); a temporal
# kind must fit inside this one.
TEMPORAL_KIND = ProblemKind(version=2)
for feature, values in {
    "problem_class": ["ACTION_BASED"],
    "time": ["CONTINUOUS_TIME", "TIMED_EFFECTS"],
    "expression_duration": [
        "INT_TYPE_DURATIONS",
        "REAL_TYPE_DURATIONS",
        "STATIC_FLUENTS_IN_DURATIONS",
    ],
    "typing": ["FLAT_TYPING"],
    "fluents_type": ["INT_FLUENTS"],
    "problem_type": ["SIMPLE_NUMERIC_PLANNING"],
    "conditions_kind": ["NEGATIVE_CONDITIONS", "DISJUNCTIVE_CONDITIONS", "EQUALITIES"],
    "effects_kind": ["INCREASE_EFFECTS", "DECREASE_EFFECTS"],
}.items():
    setter = getattr(TEMPORAL_KIND, f"set_{feature}")
    for value in values:
        setter(value)
    if feature != "problem_class":
        # What we declare is the union; ``supports`` narrows temporal kinds.
        for value in values:
            getattr(SUPPORTED_KIND, f"set_{feature}")(value)


def supports(kind: ProblemKind) -> bool:
    """Whether we plan problems of ``kind``: inside ``SUPPORTED_KIND``, and a
    temporal one inside ``TEMPORAL_KIND`` with no timed effect on a number."""
    if not kind <= SUPPORTED_KIND:
        return False
    if not (kind.has_continuous_time() or kind.has_discrete_time() or kind.has_timed_effects()):
        return True
    numeric = kind.has_int_fluents() or kind.has_real_fluents()
    return kind <= TEMPORAL_KIND and not (kind.has_timed_effects() and numeric)
