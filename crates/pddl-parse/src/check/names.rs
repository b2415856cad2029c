//! Case-insensitive keys and the bits of PDDL text used in `help:` lines.

use crate::ast::{Skeleton, Type, TypedName};

/// `rover` or `(either a b)`.
pub(super) fn type_text(ty: &Type) -> String {
    match ty {
        Type::Name(name) => name.text.clone(),
        Type::Either(names, _) => {
            let names: Vec<&str> = names.iter().map(|it| it.text.as_str()).collect();
            format!("(either {})", names.join(" "))
        }
    }
}

/// `?x - rover ?y - waypoint`, as written (types omitted where none was).
pub(super) fn typed_list_text(list: &[TypedName]) -> String {
    let parts: Vec<String> = list
        .iter()
        .map(|entry| match &entry.ty {
            Some(ty) => format!("{} - {}", entry.name.text, type_text(ty)),
            None => entry.name.text.clone(),
        })
        .collect();
    parts.join(" ")
}

/// `(at ?x - rover ?y - waypoint)`.
pub(super) fn skeleton_text(skeleton: &Skeleton) -> String {
    if skeleton.params.is_empty() {
        format!("({})", skeleton.name.text)
    } else {
        format!(
            "({} {})",
            skeleton.name.text,
            typed_list_text(&skeleton.params)
        )
    }
}

/// `(name ?a1 ?a2)` with `arity` placeholder parameters, for declaring
/// something that was used but never declared.
pub(super) fn placeholder_skeleton(name: &str, arity: usize) -> String {
    let mut res = format!("({name}");
    for idx in 1..=arity {
        res.push_str(&format!(" ?a{idx} - object"));
    }
    res.push(')');
    res
}

/// The candidate closest to `wanted` if it is close enough to be a likely
/// typo (edit distance at most a third of the length, and at most 3).
/// Only called on the error path, so a linear scan is fine.
pub(crate) fn similar<'c>(
    wanted: &str,
    candidates: impl Iterator<Item = &'c str>,
) -> Option<&'c str> {
    let wanted = wanted.to_ascii_lowercase();
    let limit = (wanted.chars().count() / 3).clamp(1, 3);
    candidates
        .map(|candidate| {
            (
                edit_distance(&wanted, &candidate.to_ascii_lowercase()),
                candidate,
            )
        })
        .filter(|(distance, _)| *distance <= limit)
        .min_by_key(|(distance, _)| *distance)
        .map(|(_, candidate)| candidate)
}

fn edit_distance(left: &str, right: &str) -> usize {
    let right: Vec<char> = right.chars().collect();
    let mut previous: Vec<usize> = (0..=right.len()).collect();
    let mut current = vec![0; right.len() + 1];
    for (left_idx, left_char) in left.chars().enumerate() {
        current[0] = left_idx + 1;
        for (right_idx, right_char) in right.iter().enumerate() {
            let substitution = previous[right_idx] + usize::from(left_char != *right_char);
            current[right_idx + 1] = substitution
                .min(previous[right_idx + 1] + 1)
                .min(current[right_idx] + 1);
        }
        std::mem::swap(&mut previous, &mut current);
    }
    previous[right.len()]
}
