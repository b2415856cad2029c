//! k-nearest-neighbour density over one TD column.
//!
//! The score of a value is its mean distance to its `k` nearest TD values,
//! divided by the TD's own scale: the mean, over TD points, of each point's
//! mean distance to its `k` nearest *other* TD points (floored by the
//! attribute's resolution and by a thousandth of the TD spread, so a column of
//! repeated integers does not make every new value infinitely far). A value
//! is anomalous when its score exceeds `threshold` (default 3).
//!
//! Because the score averages over `k` neighbours (default 3), one or two
//! noisy successes next to a failing value do not make it look normal, which
//! the paper's exact test cannot offer.

use std::collections::{BTreeMap, BTreeSet};
use std::ops::Bound;

use super::{sort_anomalies, Anomaly, AnomalyKind, DetectionInput, Detector};
use crate::attributes::AttributeIdx;
use crate::config::Config;

/// k-NN distance detector.
#[derive(Debug, Clone, Copy)]
pub struct DensityDetector {
    /// Neighbours.
    pub k: usize,
    /// Score threshold.
    pub(crate) threshold: f64,
}

impl DensityDetector {
    /// The detector with the configuration's parameters.
    pub(crate) fn from_config(config: &Config) -> DensityDetector {
        DensityDetector {
            k: config.density_k,
            threshold: config.density_threshold,
        }
    }

    /// The score of `value` against `column` (non-empty), on a column
    /// built for it.
    #[cfg(test)]
    pub fn score(&self, column: &[f64], value: f64, resolution: f64) -> f64 {
        self.score_on(&TdColumn::new(column, self.k), value, resolution)
    }

    /// The score of `value` against a kept column (non-empty), built for
    /// this detector's `k`.
    fn score_on(&self, column: &TdColumn, value: f64, resolution: f64) -> f64 {
        let n = column.len();
        let k = self.k.min(n).max(1);
        let distance = column.mean_knn_distance(value, k);
        let scale = if n < 2 { 0.0 } else { column.scale() };
        let floor = resolution
            .max(column.spread() / 1000.0)
            .max(f64::MIN_POSITIVE);
        distance / scale.max(floor)
    }
}

impl Detector for DensityDetector {
    fn detect(&self, input: &DetectionInput<'_>) -> Vec<Anomaly> {
        let mut res = Vec::new();
        for (attribute_idx, value) in input.failed.iter().enumerate() {
            let Some(value) = *value else { continue };
            let attribute = AttributeIdx(attribute_idx);
            // The caller's column kept up to date as successes arrive, or
            // one built now: the same numbers either way.
            let fresh;
            let column = match input.kept.get(attribute_idx) {
                Some(kept) if kept.k == self.k.max(1) => kept,
                _ => {
                    fresh = TdColumn::new(&input.column(attribute), self.k);
                    &fresh
                }
            };
            if column.len() == 0 {
                continue;
            }
            // A value inside the successes' range and closer to one of them
            // than the sensing noise cannot be told from that success's
            // reading: the noise, not the value, made the gap.
            let noise = input.noise.get(attribute_idx).copied().unwrap_or(0.0);
            if noise > 0.0 && column.within_noise_of_a_member(value, noise) {
                continue;
            }
            let score = self.score_on(column, value, input.resolution[attribute_idx]);
            if score > self.threshold {
                res.push(Anomaly {
                    attribute,
                    value,
                    partner: None,
                    score,
                    kind: AnomalyKind::Point,
                });
            }
        }
        sort_anomalies(&mut res);
        res
    }
}

/// One TD column kept sorted as successes arrive (and leave), with each
/// member's mean distance to its `k` nearest other members and their sum:
/// what the density score reads, so a failure costs O(k log n) instead of
/// a sort of the whole column (a store of 100,000 executions scores tens of
/// thousands of failures against tens of thousands of successes).
///
/// A new or removed member changes the k-NN distance only of the members
/// with fewer than `k` others between them and it in sorted order (any
/// member farther has `k` others at least as near), so only those are
/// computed again. The sum is kept exactly ([`ExactSum`]), so the scale
/// does not depend on the order members came and went.
#[derive(Debug, Clone)]
pub(crate) struct TdColumn {
    /// The neighbours each member's k-NN distance is over (at least 1).
    k: usize,
    /// The members in the order they came (the TD column), with their ids.
    values: Vec<f64>,
    ids: Vec<u64>,
    /// The members sorted (by value in total order, then id).
    sorted: BTreeSet<(OrderKey, u64)>,
    /// Per member id: its value and its mean distance to its `k` nearest
    /// other members.
    members: BTreeMap<u64, (f64, f64)>,
    knn_sum: ExactSum,
    next_id: u64,
}

impl TdColumn {
    /// The column of `values`, for a detector's `k`.
    pub(crate) fn new(values: &[f64], k: usize) -> TdColumn {
        let mut res = TdColumn {
            k: k.max(1),
            values: Vec::with_capacity(values.len()),
            ids: Vec::with_capacity(values.len()),
            sorted: BTreeSet::new(),
            members: BTreeMap::new(),
            knn_sum: ExactSum::default(),
            next_id: 0,
        };
        // All at once: sorted first, then every member's distance once.
        for value in values {
            let id = res.next_id;
            res.next_id += 1;
            res.values.push(*value);
            res.ids.push(id);
            res.sorted.insert((OrderKey::of(*value), id));
            res.members.insert(id, (*value, 0.0));
        }
        let ids = res.ids.clone();
        for id in ids {
            res.refresh(id);
        }
        res
    }

    pub(crate) fn len(&self) -> usize {
        self.values.len()
    }

    /// The members in the order they came.
    pub(crate) fn values(&self) -> &[f64] {
        &self.values
    }

    /// Adds a member at the end of the column; returns its id.
    pub(crate) fn push(&mut self, value: f64) -> u64 {
        let id = self.next_id;
        self.next_id += 1;
        self.values.push(value);
        self.ids.push(id);
        self.sorted.insert((OrderKey::of(value), id));
        self.members.insert(id, (value, 0.0));
        for neighbour in self.neighbours_of((OrderKey::of(value), id)) {
            self.refresh(neighbour);
        }
        id
    }

    /// Removes the member `id` (from [`TdColumn::push`], or the `idx`th of
    /// [`TdColumn::new`]); `false` if there is none. The engine's TD only
    /// grows (a success is never forgotten within a run), so only the
    /// tests take members away, to show the column stays what a fresh sort
    /// gives either way.
    #[cfg_attr(not(test), allow(dead_code))]
    pub(crate) fn remove(&mut self, id: u64) -> bool {
        let Some((value, knn)) = self.members.remove(&id) else {
            return false;
        };
        self.knn_sum.add(-knn);
        let key = (OrderKey::of(value), id);
        self.sorted.remove(&key);
        if let Ok(position) = self.ids.binary_search(&id) {
            self.ids.remove(position);
            self.values.remove(position);
        }
        for neighbour in self.neighbours_of(key) {
            self.refresh(neighbour);
        }
        true
    }

    /// The members that could have `key` among their `k` nearest: up to
    /// `k + 1` on each side of it in sorted order.
    fn neighbours_of(&self, key: (OrderKey, u64)) -> Vec<u64> {
        let below = self.sorted.range(..key).rev().take(self.k + 1);
        let above = self.sorted.range(key..).take(self.k + 2);
        below.chain(above).map(|it| it.1).collect()
    }

    /// Computes member `id`'s k-NN distance again and puts it in the sum.
    fn refresh(&mut self, id: u64) {
        let Some(&(value, old)) = self.members.get(&id) else {
            return;
        };
        let key = (OrderKey::of(value), id);
        let below = self.sorted.range(..key).rev().map(|it| it.0);
        let above = self
            .sorted
            .range((Bound::Excluded(key), Bound::Unbounded))
            .map(|it| it.0);
        let knn = mean_of_nearest(value, below, above, self.k);
        self.knn_sum.add(-old);
        self.knn_sum.add(knn);
        self.members.insert(id, (value, knn));
    }

    /// The mean distance from `value` to its `k` nearest members.
    fn mean_knn_distance(&self, value: f64, k: usize) -> f64 {
        let key = (OrderKey::of(value), 0);
        let below = self.sorted.range(..key).rev().map(|it| it.0);
        let above = self.sorted.range(key..).map(|it| it.0);
        mean_of_nearest(value, below, above, k)
    }

    /// The mean over members of each one's mean distance to its `k`
    /// nearest other members.
    fn scale(&self) -> f64 {
        self.knn_sum.value() / self.len() as f64
    }

    /// The largest member minus the smallest (NaN readings aside); 0 for
    /// an empty column.
    pub(crate) fn spread(&self) -> f64 {
        match (self.min(), self.max()) {
            (Some(min), Some(max)) => max - min,
            _ => 0.0,
        }
    }

    pub(crate) fn min(&self) -> Option<f64> {
        self.sorted.iter().map(|it| it.0 .0).find(|it| !it.is_nan())
    }

    pub(crate) fn max(&self) -> Option<f64> {
        self.sorted
            .iter()
            .rev()
            .map(|it| it.0 .0)
            .find(|it| !it.is_nan())
    }

    /// Whether `value` is inside the members' range and within `noise` of
    /// one of them.
    fn within_noise_of_a_member(&self, value: f64, noise: f64) -> bool {
        let (Some(min), Some(max)) = (self.min(), self.max()) else {
            return false;
        };
        let key = (OrderKey::of(value), 0);
        let below = self.sorted.range(..key).next_back().map(|it| it.0 .0);
        let above = self.sorted.range(key..).next().map(|it| it.0 .0);
        (min..=max).contains(&value)
            && below
                .into_iter()
                .chain(above)
                .any(|it| (it - value).abs() <= noise)
    }
}

/// The `k` smallest distances to `value` among the members below (walked
/// downwards) and above (upwards), taken nearest first (the order a full
/// sort of the distances gives, so the sum is the same).
fn mean_of_nearest(
    value: f64,
    below: impl Iterator<Item = OrderKey>,
    above: impl Iterator<Item = OrderKey>,
    k: usize,
) -> f64 {
    let mut below = below.map(|it| (value - it.0).abs()).peekable();
    let mut above = above.map(|it| (it.0 - value).abs()).peekable();
    let mut sum = 0.0;
    let mut n_taken = 0;
    while n_taken < k {
        let distance = match (below.peek(), above.peek()) {
            (Some(down), Some(up)) if down <= up => below.next(),
            (_, Some(_)) => above.next(),
            (Some(_), None) => below.next(),
            (None, None) => break,
        };
        sum += distance.unwrap_or(0.0);
        n_taken += 1;
    }
    if n_taken == 0 {
        0.0
    } else {
        sum / n_taken as f64
    }
}

/// An `f64` ordered as `f64::total_cmp` orders it.
#[derive(Debug, Clone, Copy)]
struct OrderKey(f64);

impl OrderKey {
    fn of(value: f64) -> OrderKey {
        OrderKey(value)
    }
}

impl PartialEq for OrderKey {
    fn eq(&self, other: &OrderKey) -> bool {
        self.0.total_cmp(&other.0).is_eq()
    }
}

impl Eq for OrderKey {}

impl PartialOrd for OrderKey {
    fn partial_cmp(&self, other: &OrderKey) -> Option<std::cmp::Ordering> {
        Some(self.cmp(other))
    }
}

impl Ord for OrderKey {
    fn cmp(&self, other: &OrderKey) -> std::cmp::Ordering {
        self.0.total_cmp(&other.0)
    }
}

/// A sum of non-negative `f64`s kept exactly, each taken away again by
/// adding its negation, so adding and taking away in any order gives the
/// same value, read rounded (within an ulp or two of the exact sum). Fixed
/// point over 32-bit limbs spanning every finite `f64`; infinite and NaN
/// terms are counted aside and make the sum what float addition gives.
#[derive(Debug, Clone)]
struct ExactSum {
    /// Limb `idx` weighs 2^(32 idx - 1074); not carried until read.
    limbs: Vec<i64>,
    n_unnormalised: u32,
    /// Infinite terms in, less those taken away.
    n_infinite: i64,
    /// NaN terms in, less those taken away.
    n_nan: i64,
}

const N_LIMBS: usize = 2098_usize.div_ceil(32) + 3;

impl Default for ExactSum {
    fn default() -> ExactSum {
        ExactSum {
            limbs: vec![0; N_LIMBS],
            n_unnormalised: 0,
            n_infinite: 0,
            n_nan: 0,
        }
    }
}

impl ExactSum {
    /// Adds `term` (a negative term takes away).
    fn add(&mut self, term: f64) {
        // Negating flips a NaN's sign bit too, so its count goes by sign.
        let sign = if term.is_sign_negative() { -1 } else { 1 };
        if term.is_nan() {
            self.n_nan += sign;
            return;
        }
        if term.is_infinite() {
            self.n_infinite += sign;
            return;
        }
        if term == 0.0 {
            return;
        }
        let bits = term.abs().to_bits();
        let exponent = (bits >> 52) as usize;
        let fraction = bits & ((1 << 52) - 1);
        // term = mantissa * 2^(offset - 1074)
        let (mantissa, offset) = if exponent == 0 {
            (fraction, 0)
        } else {
            (fraction | (1 << 52), exponent - 1)
        };
        let shifted = u128::from(mantissa) << (offset % 32);
        for part in 0..3 {
            let limb = ((shifted >> (32 * part)) & 0xffff_ffff) as i64;
            self.limbs[offset / 32 + part] += sign * limb;
        }
        self.n_unnormalised += 1;
        if self.n_unnormalised >= 1 << 30 {
            self.normalise();
        }
    }

    fn normalise(&mut self) {
        let mut carry = 0;
        for limb in &mut self.limbs {
            let total = *limb + carry;
            carry = total >> 32;
            *limb = total & 0xffff_ffff;
        }
        // A negative total leaves a borrow above the top limb.
        if let Some(top) = self.limbs.last_mut() {
            *top += carry << 32;
        }
        self.n_unnormalised = 0;
    }

    /// The sum, rounded.
    fn value(&self) -> f64 {
        if self.n_nan != 0 {
            return f64::NAN;
        }
        if self.n_infinite != 0 {
            return f64::INFINITY;
        }
        let mut normal = self.clone();
        normal.normalise();
        let negative = normal.limbs.last().is_some_and(|it| *it < 0);
        if negative {
            // Two's complement over the limbs: negate, carry again.
            for limb in &mut normal.limbs {
                *limb = -*limb;
            }
            normal.normalise();
        }
        let mut res = 0.0;
        for (idx, limb) in normal.limbs.iter().enumerate().rev() {
            if *limb != 0 {
                res += *limb as f64 * power_of_two(32 * idx as i32 - 1074);
            }
        }
        if negative {
            -res
        } else {
            res
        }
    }
}

/// 2^exponent, for exponents from -1074 up (infinite past the largest).
fn power_of_two(exponent: i32) -> f64 {
    if exponent > 1023 {
        f64::INFINITY
    } else if exponent >= -1022 {
        f64::from_bits(((exponent + 1023) as u64) << 52)
    } else {
        f64::from_bits(1 << (exponent + 1074))
    }
}

#[cfg(test)]
mod tests {
    use proptest::prelude::*;

    use super::{ExactSum, TdColumn};

    /// The mean of the `k` smallest distances from `value` to `column`
    /// (without member `skip`), by sorting them all.
    fn reference(column: &[f64], value: f64, k: usize, skip: Option<usize>) -> f64 {
        let mut distances: Vec<f64> = column
            .iter()
            .enumerate()
            .filter(|(idx, _)| Some(*idx) != skip)
            .map(|(_, it)| (it - value).abs())
            .collect();
        distances.sort_by(f64::total_cmp);
        let k = k.min(distances.len());
        if k == 0 {
            return 0.0;
        }
        distances[..k].iter().sum::<f64>() / k as f64
    }

    /// Each member's k-NN distance, in column order.
    fn member_distances(column: &TdColumn) -> Vec<f64> {
        column.ids.iter().map(|id| column.members[id].1).collect()
    }

    /// The walk gives what sorting every distance gives, to the bit,
    /// ties and repeated values included.
    #[test]
    fn nearest_members_match_a_full_sort() {
        let column = [20.0, 16.0, 21.5, 16.0, 18.25, 23.0, 19.0, 16.0, 22.1, 17.3];
        for k in 1..=column.len() {
            let sorted = TdColumn::new(&column, k);
            for value in [15.0, 16.0, 17.0, 18.25, 19.9, 23.0, 30.0] {
                assert_eq!(
                    sorted.mean_knn_distance(value, k).to_bits(),
                    reference(&column, value, k, None).to_bits(),
                    "value {value}, k {k}"
                );
            }
            for (idx, distance) in member_distances(&sorted).iter().enumerate() {
                assert_eq!(
                    distance.to_bits(),
                    reference(&column, column[idx], k, Some(idx)).to_bits(),
                    "member {idx}, k {k}"
                );
            }
        }
    }

    #[test]
    fn an_exact_sum_does_not_depend_on_the_order() {
        let terms = [1e300, 1.0, 1e-300, 3.5, 5e-324, 0.1, 1e16, 0.0];
        let mut forwards = ExactSum::default();
        terms.iter().for_each(|it| forwards.add(*it));
        let mut backwards = ExactSum::default();
        terms.iter().rev().for_each(|it| backwards.add(*it));
        backwards.add(7.25);
        backwards.add(-7.25);
        assert_eq!(forwards.value().to_bits(), backwards.value().to_bits());
        assert_eq!(forwards.value(), 1e300);
        let mut small = ExactSum::default();
        [0.1, 0.2, 0.3].iter().for_each(|it| small.add(*it));
        small.add(-0.2);
        assert_eq!(small.value(), 0.1 + 0.3);
        small.add(f64::INFINITY);
        assert_eq!(small.value(), f64::INFINITY);
        small.add(-f64::INFINITY);
        assert_eq!(small.value(), 0.1 + 0.3);
    }

    #[derive(Debug, Clone)]
    enum Edit {
        Push(f64),
        /// The member at this place (modulo the length) leaves.
        Remove(usize),
    }

    fn edit() -> impl Strategy<Value = Edit> {
        prop_oneof![
            // Repeated integer readings (ties), and spread-out ones.
            3 => (0_i32..12).prop_map(|it| Edit::Push(f64::from(it))),
            2 => (-1e3_f64..1e3).prop_map(Edit::Push),
            2 => any::<usize>().prop_map(Edit::Remove),
        ]
    }

    proptest! {
        /// After any inserts and removals, the kept column is what a fresh
        /// sort of its members gives: the same members in order, the same
        /// k-NN distance of each (to the bit), the same scale (to the bit:
        /// the sum is exact), close to the plain sum in column order, and
        /// the same scores.
        #[test]
        fn kept_column_equals_a_fresh_sort(
            edits in proptest::collection::vec(edit(), 0..120),
            k in 1_usize..6,
            probe in -1.1e3_f64..1.1e3,
        ) {
            let mut kept = TdColumn::new(&[], k);
            for edit in &edits {
                match edit {
                    Edit::Push(value) => {
                        kept.push(*value);
                    }
                    Edit::Remove(place) if kept.len() > 0 => {
                        let id = kept.ids[place % kept.len()];
                        prop_assert!(kept.remove(id));
                    }
                    Edit::Remove(_) => {}
                }
            }
            let values = kept.values().to_vec();
            let fresh = TdColumn::new(&values, k);
            prop_assert_eq!(kept.len(), values.len());
            prop_assert_eq!(fresh.values(), &values[..]);
            let kept_distances: Vec<u64> =
                member_distances(&kept).iter().map(|it| it.to_bits()).collect();
            let fresh_distances: Vec<u64> =
                member_distances(&fresh).iter().map(|it| it.to_bits()).collect();
            prop_assert_eq!(&kept_distances, &fresh_distances);
            for (idx, distance) in member_distances(&kept).iter().enumerate() {
                prop_assert_eq!(
                    distance.to_bits(),
                    reference(&values, values[idx], k, Some(idx)).to_bits()
                );
            }
            prop_assert_eq!(kept.min(), values.iter().copied().reduce(f64::min));
            prop_assert_eq!(kept.max(), values.iter().copied().reduce(f64::max));
            if values.len() >= 2 {
                prop_assert_eq!(kept.scale().to_bits(), fresh.scale().to_bits());
                let plain = (0..values.len())
                    .map(|idx| reference(&values, values[idx], k, Some(idx)))
                    .sum::<f64>()
                    / values.len() as f64;
                prop_assert!((kept.scale() - plain).abs() <= plain.abs() * 1e-12);
                let detector = super::DensityDetector { k, threshold: 3.0 };
                prop_assert_eq!(
                    detector.score_on(&kept, probe, 1e-6).to_bits(),
                    detector.score(&values, probe, 1e-6).to_bits()
                );
                prop_assert_eq!(
                    kept.mean_knn_distance(probe, k.min(values.len())).to_bits(),
                    reference(&values, probe, k, None).to_bits()
                );
            }
        }
    }
}
