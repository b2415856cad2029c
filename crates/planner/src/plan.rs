//! Plans as sequences of ground action instances, independent of how they
//! were found or which format they were read from.
//!
//! [`Plan::parse`] reads the plan formats of the planners we replace or
//! compare with, detecting which one it is given:
//!
//! | format | step line | surrounding text |
//! |---|---|---|
//! | POPF | `0.000: (goto nao wp0 wp2)  [0.001]` | `; Plan found`, `; Time 0.00`, progress lines; only the block after the last `; Time` is read, as ROSPlan does |
//! | ENHSP | `0.0: (goto nao wp0 wp2)`; temporal `0.000: (calibrate s i) [5.000]` | log lines, `Found Plan:` header, `Plan-Length:12` summary |
//! | IPC (VAL) | `(goto nao wp0 wp2)` | `;` comments such as `; cost = 3 (unit cost)` |
//! | Metric-FF | `step    0: GOTO NAO WP0 WP2`, then `1: ...` | the rest of FF's log |
//! | JSON | `{"action":"goto","args":["nao","wp0","wp2"],"time":0,"duration":1}` in `"steps"` | what `plan --format json` writes; other members ignored |
//!
//! The writers ([`Plan::to_popf`], [`Plan::to_ipc`], [`Plan::to_enhsp`],
//! [`Plan::to_json`]) print names in lower case, separated by single spaces,
//! because ROSPlan's plan parser splits parameters on single spaces and its
//! knowledge base lowercases every identifier.

use std::fmt::Write as _;

/// One step of a sequential plan: `(name arg1 ... argn)`.
#[derive(Clone, Debug, PartialEq)]
pub struct PlanStep {
    /// Action name, as written in the domain (compared case-insensitively).
    pub action: String,
    /// Object names, as written in the problem (compared case-insensitively).
    pub args: Vec<String>,
    /// Start time when the format gives one (POPF `0.000:`), else `None`.
    pub time: Option<f64>,
    /// Duration when the format gives one (POPF `[0.001]`), else `None`.
    pub duration: Option<f64>,
}

/// A sequential plan.
#[derive(Clone, Debug, Default, PartialEq)]
pub struct Plan {
    /// The steps, in the order they were written or found; when every
    /// step has a time, [`Plan::execution_order`] is the order to run them.
    pub steps: Vec<PlanStep>,
}

/// The plan formats [`Plan::parse`] understands.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash)]
pub(crate) enum PlanFormat {
    /// POPF/OPTIC output as ROSPlan's POPF interface reads it.
    Popf,
    /// ENHSP's standard output or its `-sp` plan file.
    Enhsp,
    /// One `(action args)` per line, as VAL reads it; a temporal plan as
    /// `t: (action args) [d]`.
    Ipc,
    /// Metric-FF's `step N: ACTION ARGS` listing.
    MetricFf,
    /// What [`Plan::to_json`] writes: an object with a `steps` array.
    Json,
}

/// Why a plan text could not be read. Lines and columns count from 1;
/// columns count characters.
#[derive(Clone, Debug, PartialEq, thiserror::Error)]
#[error("{line}:{column}: {message}")]
pub struct PlanParseError {
    /// Line of the offending text.
    pub line: usize,
    /// Column of the offending text.
    pub column: usize,
    /// What is wrong, then what was expected.
    pub message: String,
}

/// Duration and spacing of steps in POPF output: POPF prints instantaneous
/// actions with duration 0.001 and ROSPlan dispatches in start-time order.
const POPF_STEP: f64 = 0.001;

impl PlanStep {
    /// A step with no time or duration.
    pub fn new(
        action: impl Into<String>,
        args: impl IntoIterator<Item = impl Into<String>>,
    ) -> Self {
        PlanStep {
            action: action.into(),
            args: args.into_iter().map(Into::into).collect(),
            time: None,
            duration: None,
        }
    }

    /// `(name arg1 ... argn)` in lower case with single spaces.
    pub fn to_pddl(&self) -> String {
        let mut res = format!("({}", self.action.to_ascii_lowercase());
        for arg in &self.args {
            res.push(' ');
            res.push_str(&arg.to_ascii_lowercase());
        }
        res.push(')');
        res
    }

    #[cfg(test)]
    /// Whether both steps name the same action instance (case-insensitive,
    /// times and durations ignored).
    pub(crate) fn same_instance(&self, other: &PlanStep) -> bool {
        self.action.eq_ignore_ascii_case(&other.action)
            && self.args.len() == other.args.len()
            && self
                .args
                .iter()
                .zip(&other.args)
                .all(|(left, right)| left.eq_ignore_ascii_case(right))
    }
}

impl Plan {
    /// Reads a plan in any of the [`PlanFormat`]s, detecting which.
    pub fn parse(text: &str) -> Result<Plan, PlanParseError> {
        Plan::parse_as(text, detect_format(text))
    }

    /// Reads a plan in the given format.
    pub(crate) fn parse_as(text: &str, format: PlanFormat) -> Result<Plan, PlanParseError> {
        let lines: Vec<&str> = text.lines().collect();
        match format {
            PlanFormat::MetricFf => parse_metric_ff(&lines),
            PlanFormat::Json => parse_json(text),
            PlanFormat::Popf => parse_paren_block(&lines, popf_block(&lines)),
            PlanFormat::Enhsp => parse_paren_block(&lines, enhsp_block(&lines)),
            PlanFormat::Ipc => parse_paren_block(
                &lines,
                Block {
                    start: 0,
                    end: lines.len(),
                    tolerate_text: false,
                },
            ),
        }
    }

    /// Indices into [`Plan::steps`] in the order the steps run: by start
    /// time when every step has one (steps with equal times keep the order
    /// they were written in, as VAL does), else as written. POPF and ENHSP
    /// plans are not always written in time order, and a plan without
    /// times has only its line order.
    pub(crate) fn execution_order(&self) -> Vec<usize> {
        let mut res: Vec<usize> = (0..self.steps.len()).collect();
        let times: Option<Vec<f64>> = self.steps.iter().map(|it| it.time).collect();
        if let Some(times) = times {
            // A stable sort, so equal times keep the written order.
            res.sort_by(|left, right| times[*left].total_cmp(&times[*right]));
        }
        res
    }

    /// The number of steps.
    pub fn len(&self) -> usize {
        self.steps.len()
    }

    /// Whether the plan has no step.
    pub fn is_empty(&self) -> bool {
        self.steps.is_empty()
    }

    #[cfg(test)]
    /// Whether both plans have the same action instances in the same order
    /// (case-insensitive, times and durations ignored).
    pub(crate) fn same_actions(&self, other: &Plan) -> bool {
        self.steps.len() == other.steps.len()
            && self
                .steps
                .iter()
                .zip(&other.steps)
                .all(|(left, right)| left.same_instance(right))
    }

    /// The output ROSPlan's POPF planner interface and plan parsers accept:
    /// `; Plan found`, `; Time <seconds>`, one `0.000: (a x y)  [0.001]` line
    /// per step at times 0.000, 0.001, ..., then a blank line (the parser
    /// stops at the first line shorter than two characters).
    pub fn to_popf(&self, time_secs: f64) -> String {
        let mut res = String::from("; Plan found\n");
        let _ = writeln!(res, "; Time {time_secs:.3}");
        for (idx, step) in self.steps.iter().enumerate() {
            // A sequential plan's steps are spaced by POPF's epsilon.
            let (start, duration) = match (step.time, step.duration) {
                (Some(start), Some(duration)) => (start, duration),
                _ => (idx as f64 * POPF_STEP, POPF_STEP),
            };
            let _ = writeln!(res, "{}", timed_line(start, step, duration, "  "));
        }
        res.push('\n');
        res
    }

    /// One `(action args)` per line, as VAL reads it; a temporal plan as
    /// `t: (action args) [d]`.
    pub fn to_ipc(&self) -> String {
        let mut res = String::new();
        for step in &self.steps {
            // Temporal plans as the IPC temporal tracks write them.
            if let (Some(start), Some(duration)) = (step.time, step.duration) {
                res.push_str(&timed_line(start, step, duration, " "));
            } else {
                res.push_str(&step.to_pddl());
            }
            res.push('\n');
        }
        res
    }

    /// ENHSP's stdout layout: `Found Plan:`, `0.0: (a x y)` lines counting
    /// up by one, a blank line and `Plan-Length:N`.
    pub fn to_enhsp(&self) -> String {
        let mut res = String::from("Found Plan:\n");
        for (idx, step) in self.steps.iter().enumerate() {
            match (step.time, step.duration) {
                // A temporal plan as ENHSP prints one: start and duration.
                (Some(start), Some(duration)) => {
                    let _ = writeln!(res, "{}", timed_line(start, step, duration, " "));
                }
                _ => {
                    let _ = writeln!(res, "{idx}.0: {}", step.to_pddl());
                }
            }
        }
        let _ = write!(res, "\nPlan-Length:{}\n", self.steps.len());
        res
    }

    /// `{"steps":[{"action":"goto","args":["nao","wp0","wp2"]}, ...]}`, with
    /// `time` and `duration` members on steps that have them. Names are
    /// lower case.
    pub fn to_json(&self) -> String {
        let view = JsonPlan {
            steps: self
                .steps
                .iter()
                .map(|step| JsonStep {
                    action: step.action.to_ascii_lowercase(),
                    args: step
                        .args
                        .iter()
                        .map(|arg| arg.to_ascii_lowercase())
                        .collect(),
                    time: step.time.filter(|it| it.is_finite()),
                    duration: step.duration.filter(|it| it.is_finite()),
                })
                .collect(),
        };
        // Strings and finite numbers under string keys: nothing to refuse.
        serde_json::to_string(&view).unwrap_or_default()
    }
}

/// What [`Plan::to_json`] writes: names lower case, no time or duration
/// members where the step has none.
#[derive(serde::Serialize)]
struct JsonPlan {
    steps: Vec<JsonStep>,
}

#[derive(serde::Serialize)]
struct JsonStep {
    action: String,
    args: Vec<String>,
    #[serde(skip_serializing_if = "Option::is_none", serialize_with = "json_time")]
    time: Option<f64>,
    #[serde(skip_serializing_if = "Option::is_none", serialize_with = "json_time")]
    duration: Option<f64>,
}

/// A whole time as an integer (`2`, not serde_json's `2.0`), as the plan
/// formats print it; any other as the shortest decimal that reads back.
fn json_time<S: serde::Serializer>(value: &Option<f64>, serializer: S) -> Result<S::Ok, S::Error> {
    match value {
        // Below 2^53 every whole f64 is an exact i64.
        Some(value) if value.fract() == 0.0 && value.abs() < 9_007_199_254_740_992.0 => {
            serializer.serialize_i64(*value as i64)
        }
        Some(value) => serializer.serialize_f64(*value),
        None => serializer.serialize_none(),
    }
}

/// `start: (action args)<gap>[duration]`, the step line of temporal plans
/// (POPF puts two spaces before the duration, VAL and ENHSP one).
fn timed_line(start: f64, step: &PlanStep, duration: f64, gap: &str) -> String {
    format!(
        "{}: {}{gap}[{}]",
        time_text(start),
        step.to_pddl(),
        time_text(duration)
    )
}

/// A time or duration with POPF's three decimals when that is exact (up to
/// float rounding), with every digit otherwise: a duration of 2.3456 must
/// not come back as 2.346.
fn time_text(value: f64) -> String {
    let rounded = (value * 1000.0).round() / 1000.0;
    if (rounded - value).abs() <= 1e-9 * value.abs().max(1.0) {
        format!("{rounded:.3}")
    } else {
        format!("{value}")
    }
}

/// A plan as [`Plan::to_json`] writes it; members other than `steps`
/// (a status, a cost) are not the plan and are ignored.
#[derive(serde::Deserialize)]
struct JsonPlanIn {
    steps: Option<Vec<JsonStepIn>>,
}

#[derive(serde::Deserialize)]
struct JsonStepIn {
    action: String,
    #[serde(default)]
    args: Vec<String>,
    time: Option<f64>,
    duration: Option<f64>,
}

fn parse_json(text: &str) -> Result<Plan, PlanParseError> {
    let plan: JsonPlanIn = serde_json::from_str(text).map_err(|err| PlanParseError {
        line: err.line(),
        column: err.column(),
        message: format!("not a JSON plan: {err}"),
    })?;
    let Some(steps) = plan.steps else {
        return Err(PlanParseError {
            line: 1,
            column: 1,
            message: "the JSON holds no `steps`, expected a plan as `plan --format json` writes it"
                .to_owned(),
        });
    };
    let mut res = Plan::default();
    for (idx, step) in steps.into_iter().enumerate() {
        for (what, value) in [("time", step.time), ("duration", step.duration)] {
            if value.is_some_and(|it| !(it.is_finite() && it >= 0.0)) {
                return Err(PlanParseError {
                    line: 1,
                    column: 1,
                    message: format!(
                        "step {} has {what} {}, expected a finite number >= 0",
                        idx + 1,
                        value.unwrap_or_default()
                    ),
                });
            }
        }
        res.steps.push(PlanStep {
            action: step.action,
            args: step.args,
            time: step.time,
            duration: step.duration,
        });
    }
    Ok(res)
}

/// Guesses the format of a plan text from its markers and step lines.
///
/// Metric-FF wins when a line looks like `N: NAME` without a parenthesis;
/// POPF when `; Plan found`/`;;;; Solution Found` appears or a step carries a
/// `[duration]`; ENHSP when its log markers appear or steps carry times but
/// no durations; otherwise IPC.
pub(crate) fn detect_format(text: &str) -> PlanFormat {
    // No other format starts with a brace.
    if text.trim_start().starts_with('{') {
        return PlanFormat::Json;
    }
    let mut timed_without_duration = false;
    for line in text.lines() {
        let trimmed = line.trim();
        if trimmed.contains("; Plan found") || trimmed.contains(";;;; Solution Found") {
            return PlanFormat::Popf;
        }
        if is_enhsp_marker(trimmed) {
            return PlanFormat::Enhsp;
        }
        if metric_ff_step(trimmed).is_some() {
            return PlanFormat::MetricFf;
        }
        if let Some(after_time) = strip_time_prefix(trimmed) {
            if after_time.starts_with('(') {
                if uncommented(after_time).contains('[') {
                    return PlanFormat::Popf;
                }
                timed_without_duration = true;
            }
        }
    }
    if timed_without_duration {
        PlanFormat::Enhsp
    } else {
        PlanFormat::Ipc
    }
}

fn is_enhsp_marker(trimmed: &str) -> bool {
    [
        "Found Plan",
        "Problem Solved",
        "Plan-Length:",
        "Domain parsed",
    ]
    .iter()
    .any(|marker| trimmed.starts_with(marker))
}

/// A range of lines holding the steps, and whether other text in it is log
/// output to skip rather than an error.
struct Block {
    start: usize,
    end: usize,
    tolerate_text: bool,
}

/// ROSPlan's rule: the plan is the lines after the last line containing
/// `; Time`, up to the first line shorter than two characters. The header
/// may go on after `; Time` (LPG writes `; Search time`, `; MetricValue`,
/// then a blank line), so the block starts at the first `<time>: (` step
/// line after it, skipping `;` lines and blank lines. Without a `; Time`
/// line, every step line counts and other text is skipped only if the text
/// is a POPF log.
fn popf_block(lines: &[&str]) -> Block {
    let is_log = lines
        .iter()
        .any(|it| it.contains("; Plan found") || it.contains(";;;; Solution Found"));
    match lines.iter().rposition(|it| it.contains("; Time")) {
        Some(time_idx) => {
            let after_header = time_idx + 1;
            let start = lines[after_header..]
                .iter()
                .position(|it| {
                    let trimmed = it.trim();
                    !(trimmed.is_empty() || trimmed.starts_with(';'))
                })
                .map_or(lines.len(), |offset| after_header + offset);
            let end = lines[start..]
                .iter()
                .position(|it| it.trim().len() < 2)
                .map_or(lines.len(), |offset| start + offset);
            Block {
                start,
                end,
                tolerate_text: is_log,
            }
        }
        None => Block {
            start: 0,
            end: lines.len(),
            tolerate_text: is_log,
        },
    }
}

/// ENHSP prints its plan after `Found Plan:` and ends it with a blank line;
/// its `-sp` file holds only the steps.
fn enhsp_block(lines: &[&str]) -> Block {
    let is_log = lines.iter().any(|it| is_enhsp_marker(it.trim()));
    match lines
        .iter()
        .position(|it| it.trim().starts_with("Found Plan"))
    {
        Some(header_idx) => {
            let start = header_idx + 1;
            let end = lines[start..]
                .iter()
                .position(|it| it.trim().is_empty() || it.trim().starts_with("Plan-Length"))
                .map_or(lines.len(), |offset| start + offset);
            Block {
                start,
                end,
                tolerate_text: true,
            }
        }
        None => Block {
            start: 0,
            end: lines.len(),
            tolerate_text: is_log,
        },
    }
}

fn parse_paren_block(lines: &[&str], block: Block) -> Result<Plan, PlanParseError> {
    let mut plan = Plan::default();
    for (idx, line) in lines.iter().enumerate().take(block.end).skip(block.start) {
        let line_no = idx + 1;
        let content = uncommented(line);
        let trimmed = content.trim();
        if trimmed.is_empty() {
            continue;
        }
        let looks_like_step = trimmed.starts_with('(')
            || strip_time_prefix(trimmed).is_some_and(|rest| rest.starts_with('('));
        if !looks_like_step {
            if block.tolerate_text {
                continue;
            }
            return Err(PlanParseError {
                line: line_no,
                column: column_of(line, trimmed),
                message: format!(
                    "unexpected `{}`, expected `(action args)`",
                    first_word(trimmed)
                ),
            });
        }
        plan.steps.push(parse_paren_step(line, line_no)?);
    }
    Ok(plan)
}

/// Parses `[time:] (name args) [[duration]]` on one line (comment already
/// allowed after it).
fn parse_paren_step(line: &str, line_no: usize) -> Result<PlanStep, PlanParseError> {
    let content = uncommented(line);
    let error = |at: &str, message: String| PlanParseError {
        line: line_no,
        column: column_of(line, at),
        message,
    };
    let trimmed = content.trim_start();
    let (time, rest) = match trimmed.find(':') {
        Some(colon) if !trimmed.starts_with('(') => {
            let time_text = trimmed[..colon].trim();
            let time = time_text.parse::<f64>().map_err(|_| {
                error(
                    trimmed,
                    format!("invalid time `{time_text}`, expected a number before `:`"),
                )
            })?;
            if !is_time_like(time) {
                return Err(error(
                    trimmed,
                    format!("invalid time `{time_text}`, expected a finite number >= 0"),
                ));
            }
            (Some(time), trimmed[colon + 1..].trim_start())
        }
        _ => (None, trimmed),
    };
    let Some(inner_and_rest) = rest.strip_prefix('(') else {
        return Err(error(
            rest,
            "missing `(`, expected `(action args)`".to_string(),
        ));
    };
    let Some(close) = inner_and_rest.find(')') else {
        return Err(error(rest, "unclosed `(`, expected `)`".to_string()));
    };
    let inner = &inner_and_rest[..close];
    if let Some(nested) = inner.find('(') {
        return Err(error(
            &inner[nested..],
            "unexpected `(` inside a step, expected object names".to_string(),
        ));
    }
    let mut words = inner.split_whitespace();
    let Some(action) = words.next() else {
        return Err(error(
            rest,
            "empty step `()`, expected `(action args)`".to_string(),
        ));
    };
    let args = words.map(str::to_string).collect();
    let after = inner_and_rest[close + 1..].trim();
    let duration = if after.is_empty() {
        None
    } else if let Some(bracketed) = after.strip_prefix('[') {
        let Some(end) = bracketed.find(']') else {
            return Err(error(after, "unclosed `[`, expected `]`".to_string()));
        };
        let duration_text = bracketed[..end].trim();
        let duration = duration_text.parse::<f64>().map_err(|_| {
            error(
                after,
                format!("invalid duration `{duration_text}`, expected a number"),
            )
        })?;
        if !is_time_like(duration) {
            return Err(error(
                after,
                format!("invalid duration `{duration_text}`, expected a finite number >= 0"),
            ));
        }
        // LPG-td closes its temporal steps with a stray `)`:
        // `0.0003:   (UNDOCK KENNY WP0) [2.0000])`.
        let trailing = bracketed[end + 1..].trim();
        let trailing = trailing.strip_prefix(')').map_or(trailing, str::trim);
        if !trailing.is_empty() {
            return Err(error(
                trailing,
                format!(
                    "unexpected `{}` after the step, expected end of line",
                    first_word(trailing)
                ),
            ));
        }
        Some(duration)
    } else {
        return Err(error(
            after,
            format!(
                "unexpected `{}` after the step, expected `[duration]` or end of line",
                first_word(after)
            ),
        ));
    };
    Ok(PlanStep {
        action: action.to_string(),
        args,
        time,
        duration,
    })
}

/// Whether a parsed number can be a time or a duration: `f64` parsing
/// accepts `NaN`, `inf` and `1e400` (infinite), none of which a step can
/// start at or last, and a plan starts at time 0.
fn is_time_like(value: f64) -> bool {
    value.is_finite() && value >= 0.0
}

fn parse_metric_ff(lines: &[&str]) -> Result<Plan, PlanParseError> {
    let mut plan = Plan::default();
    for line in lines {
        if let Some((index, action_and_args)) = metric_ff_step(line.trim()) {
            let mut words = action_and_args.split_whitespace();
            let Some(action) = words.next() else {
                continue;
            };
            plan.steps.push(PlanStep {
                action: action.to_string(),
                args: words.map(str::to_string).collect(),
                time: Some(index),
                duration: None,
            });
        }
    }
    Ok(plan)
}

/// Recognises Metric-FF's `step 0: NAME ARGS` and `1: NAME ARGS` lines: a
/// step number, a colon, then a name that does not start with `(`.
fn metric_ff_step(trimmed: &str) -> Option<(f64, &str)> {
    let without_keyword = trimmed
        .strip_prefix("step")
        .map_or(trimmed, str::trim_start);
    let colon = without_keyword.find(':')?;
    let number = without_keyword[..colon].trim();
    if number.is_empty() || !number.bytes().all(|it| it.is_ascii_digit()) {
        return None;
    }
    let rest = without_keyword[colon + 1..].trim();
    let first = rest.chars().next()?;
    if !(first.is_ascii_alphabetic() || first == '_') {
        return None;
    }
    Some((number.parse().ok()?, rest))
}

/// The text after `<number>:` when the line starts with a time stamp.
fn strip_time_prefix(trimmed: &str) -> Option<&str> {
    let colon = trimmed.find(':')?;
    let number = trimmed[..colon].trim();
    number.parse::<f64>().ok()?;
    Some(trimmed[colon + 1..].trim_start())
}

/// The line without a `;` comment.
fn uncommented(line: &str) -> &str {
    line.split(';').next().unwrap_or("")
}

fn first_word(text: &str) -> &str {
    text.split_whitespace().next().unwrap_or(text)
}

/// The 1-based character column where `part` (a subslice of `line`) starts.
fn column_of(line: &str, part: &str) -> usize {
    let offset = (part.as_ptr() as usize)
        .checked_sub(line.as_ptr() as usize)
        .filter(|it| *it <= line.len())
        .unwrap_or(0);
    line[..offset].chars().count() + 1
}

#[cfg(test)]
mod tests {
    use super::*;

    fn error_of(text: &str) -> String {
        match Plan::parse(text) {
            Ok(plan) => panic!("expected an error for {text:?}, got {plan:?}"),
            Err(error) => error.to_string(),
        }
    }

    #[test]
    fn steps_run_by_time_and_equal_times_keep_the_written_order() {
        let plan = Plan::parse("2.0: (c)\n0.5: (a)\n2.0: (d)\n0.5: (b)\n").unwrap();
        let names: Vec<&str> = plan
            .execution_order()
            .into_iter()
            .map(|idx| plan.steps[idx].action.as_str())
            .collect();
        assert_eq!(names, ["a", "b", "c", "d"]);
    }

    #[test]
    fn lpg_temporal_steps_with_their_stray_parenthesis_parse() {
        let text = "; MetricValue 10.00\n\n0.0003:   (UNDOCK KENNY WP0) [2.0000])\n\
                    2.0005:   (LOCALISE KENNY) [1.0000])\n";
        let plan = Plan::parse(text).unwrap();
        assert_eq!(plan.steps[1].action, "LOCALISE");
        assert_eq!(
            (plan.steps[0].time, plan.steps[0].duration),
            (Some(0.0003), Some(2.0))
        );
        assert!(error_of("0.0: (a) [1.0]) x\n").contains("unexpected `x`"));
    }

    #[test]
    fn temporal_plans_print_their_times_exactly() {
        let mut plan = Plan::parse("(a)\n(b)\n").unwrap();
        plan.steps[0].time = Some(0.0);
        plan.steps[0].duration = Some(2.3456);
        plan.steps[1].time = Some(2.3466);
        plan.steps[1].duration = Some(1.0);
        assert_eq!(plan.to_ipc(), "0.000: (a) [2.3456]\n2.3466: (b) [1.000]\n");
        assert!(plan.to_popf(0.0).contains("2.3466: (b)  [1.000]"));
    }

    #[test]
    fn steps_without_times_run_as_written() {
        let plan = Plan::parse("(b)\n(a)\n").unwrap();
        assert_eq!(plan.execution_order(), [0, 1]);
    }

    #[test]
    fn times_and_durations_must_be_finite_and_not_negative() {
        assert_eq!(
            error_of("0.0: (a)\n-1.0: (b)\n"),
            "2:1: invalid time `-1.0`, expected a finite number >= 0"
        );
        assert_eq!(
            error_of("NaN: (a)  [1]\n"),
            "1:1: invalid time `NaN`, expected a finite number >= 0"
        );
        assert_eq!(
            error_of("  1e400: (a)  [1]\n"),
            "1:3: invalid time `1e400`, expected a finite number >= 0"
        );
        assert_eq!(
            error_of("0.000: (a)  [-0.5]\n"),
            "1:13: invalid duration `-0.5`, expected a finite number >= 0"
        );
        assert_eq!(
            error_of("0.000: (a)  [inf]\n"),
            "1:13: invalid duration `inf`, expected a finite number >= 0"
        );
    }

    #[test]
    fn json_reads_back_as_the_plan_with_lower_case_names() {
        let mut plan = Plan::parse("0.0000001: (GoTo nao wp0)  [3]\n").unwrap();
        plan.steps[0].args[0] = "tab\t\u{1}back\\slash ünï".to_string();
        plan.steps.push(PlanStep::new("wait", Vec::<String>::new()));
        let text = plan.to_json();
        assert!(text.contains(r#""duration":3}"#), "{text}");
        let value: serde_json::Value = serde_json::from_str(&text).unwrap();
        let steps = value["steps"].as_array().unwrap();
        assert_eq!(steps[0]["action"], "goto");
        assert_eq!(steps[0]["args"][0], "tab\t\u{1}back\\slash ünï");
        assert_eq!(steps[0]["time"].as_f64(), Some(1e-7));
        assert_eq!(steps[1], serde_json::json!({"action": "wait", "args": []}));
    }
}
