//! A hash map from case-insensitive names to values.
//!
//! Every argument of every init atom is looked up here, and real files
//! write names in mixed case (`CEBP-pRbp1-gP`), so folding each name into a
//! fresh lower-case `String` before a `HashMap` lookup dominated the check
//! time. This table hashes and compares with ASCII case folding on the
//! fly, keeps the folded keys in one contiguous arena for cache locality,
//! and uses the multiply-rotate hash of rustc: keys come from the file
//! being checked, so flooding resistance buys nothing.

const SEED: u64 = 0x51_7c_c1_b7_27_22_0a_95;

struct Entry<V> {
    hash: u64,
    key_start: u32,
    key_len: u32,
    value: V,
}

/// Names (any case) to values, in insertion order.
pub(crate) struct NameMap<V> {
    /// Open addressing with linear probing: `entry index + 1`, 0 is empty.
    /// The length is a power of two and at least twice the entry count.
    slots: Vec<u32>,
    entries: Vec<Entry<V>>,
    /// The lower-case keys, back to back.
    keys: String,
}

impl<V> Default for NameMap<V> {
    fn default() -> NameMap<V> {
        NameMap::with_capacity(0)
    }
}

impl<V> NameMap<V> {
    /// An empty map with room for `n` names before it grows.
    pub(crate) fn with_capacity(n: usize) -> NameMap<V> {
        NameMap {
            slots: vec![0; (2 * n).next_power_of_two().max(8)],
            entries: Vec::with_capacity(n),
            keys: String::new(),
        }
    }

    /// The value for `name` in any case.
    pub(crate) fn get(&self, name: &str) -> Option<&V> {
        let idx = self.find(name, folded_hash(name))?;
        Some(&self.entries[idx].value)
    }

    /// The value for `name` in any case, to change.
    pub(crate) fn get_mut(&mut self, name: &str) -> Option<&mut V> {
        let idx = self.find(name, folded_hash(name))?;
        Some(&mut self.entries[idx].value)
    }

    /// Adds `name`, unless a name equal in any case is already there, in
    /// which case the earlier value is returned and nothing changes.
    pub(crate) fn insert(&mut self, name: &str, value: V) -> Result<(), &V> {
        let hash = folded_hash(name);
        if let Some(idx) = self.find(name, hash) {
            return Err(&self.entries[idx].value);
        }
        if 2 * (self.entries.len() + 1) > self.slots.len() {
            self.grow();
        }
        let key_start = self.keys.len() as u32;
        self.keys
            .extend(name.chars().map(|it| it.to_ascii_lowercase()));
        self.entries.push(Entry {
            hash,
            key_start,
            key_len: self.keys.len() as u32 - key_start,
            value,
        });
        let entry_idx = self.entries.len() as u32;
        self.place(hash, entry_idx);
        Ok(())
    }

    /// All values, in insertion order.
    pub(crate) fn values(&self) -> impl Iterator<Item = &V> {
        self.entries.iter().map(|entry| &entry.value)
    }

    /// Whether the map is empty.
    pub(crate) fn is_empty(&self) -> bool {
        self.entries.is_empty()
    }

    fn key(&self, entry: &Entry<V>) -> &str {
        let start = entry.key_start as usize;
        &self.keys[start..start + entry.key_len as usize]
    }

    fn find(&self, name: &str, hash: u64) -> Option<usize> {
        let mask = self.slots.len() - 1;
        let mut slot_idx = hash as usize & mask;
        loop {
            let entry_idx = self.slots[slot_idx] as usize;
            if entry_idx == 0 {
                return None;
            }
            let entry = &self.entries[entry_idx - 1];
            if entry.hash == hash && self.key(entry).eq_ignore_ascii_case(name) {
                return Some(entry_idx - 1);
            }
            slot_idx = (slot_idx + 1) & mask;
        }
    }

    fn place(&mut self, hash: u64, entry_idx: u32) {
        let mask = self.slots.len() - 1;
        let mut slot_idx = hash as usize & mask;
        while self.slots[slot_idx] != 0 {
            slot_idx = (slot_idx + 1) & mask;
        }
        self.slots[slot_idx] = entry_idx;
    }

    fn grow(&mut self) {
        self.slots = vec![0; self.slots.len() * 2];
        for idx in 0..self.entries.len() {
            let hash = self.entries[idx].hash;
            self.place(hash, idx as u32 + 1);
        }
    }
}

/// The rustc "Fx" hash of the ASCII-lower-cased bytes, eight at a time,
/// with a final rotation so the well-mixed high bits pick the slot.
fn folded_hash(name: &str) -> u64 {
    let mut hash = 0u64;
    let mut add = |word: u64| hash = (hash.rotate_left(5) ^ word).wrapping_mul(SEED);
    let bytes = name.as_bytes();
    let mut chunks = bytes.chunks_exact(8);
    for chunk in &mut chunks {
        let mut word = [0u8; 8];
        for (folded, byte) in word.iter_mut().zip(chunk) {
            *folded = byte.to_ascii_lowercase();
        }
        add(u64::from_le_bytes(word));
    }
    let mut word = [0u8; 8];
    for (folded, byte) in word.iter_mut().zip(chunks.remainder()) {
        *folded = byte.to_ascii_lowercase();
    }
    add(u64::from_le_bytes(word) ^ ((bytes.len() as u64) << 56));
    hash.rotate_left(26)
}

#[cfg(test)]
mod tests {
    use super::NameMap;

    #[test]
    fn lookups_ignore_case_and_duplicates_are_refused() {
        let mut map = NameMap::default();
        let names: Vec<String> = (0..1000).map(|idx| format!("Obj-{idx}-X")).collect();
        for (idx, name) in names.iter().enumerate() {
            assert!(map.insert(name, idx).is_ok());
        }
        for (idx, name) in names.iter().enumerate() {
            assert_eq!(map.get(&name.to_ascii_uppercase()), Some(&idx));
            assert_eq!(map.get(&name.to_ascii_lowercase()), Some(&idx));
        }
        assert_eq!(map.insert("OBJ-7-x", 0), Err(&7));
        assert_eq!(map.get("obj-1000-x"), None);
        assert_eq!(map.get(""), None);
        assert_eq!(map.values().count(), 1000);
    }
}
