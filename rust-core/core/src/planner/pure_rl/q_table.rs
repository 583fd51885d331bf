//! The sparse Q table of the pure-RL planner: only the states met during training have a row,
//! one `f32` per neighbour of the state's playing interval. A `BTreeMap` keeps rows in key order,
//! so the file is the same bytes for the same training.

use std::collections::BTreeMap;

use serde::Serialize;
use serde_json::Value;

use crate::io::json_path::JsonPath;
use crate::io::json_reader::{FromJson, JsonObject};
use crate::io::json_writer::{JsonWriter, ToJson};

/// One row as written to the planner file.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct TableEntry {
    pub key: u64,
    pub q: Vec<f32>,
}

impl FromJson for TableEntry {
    fn from_json(value: &Value, at: &JsonPath) -> crate::Result<Self> {
        let o = JsonObject::strict(value, at, &["key", "q"])?;
        Ok(TableEntry {
            key: o.field("key")?,
            q: o.field("q")?,
        })
    }
}

#[derive(Debug, Clone, Default, PartialEq)]
pub struct SparseQTable {
    rows: BTreeMap<u64, Vec<f32>>,
}

impl SparseQTable {
    pub fn new() -> Self {
        Self::default()
    }

    pub fn len(&self) -> usize {
        self.rows.len()
    }

    pub fn is_empty(&self) -> bool {
        self.rows.is_empty()
    }

    pub fn get(&self, key: u64) -> Option<&[f32]> {
        self.rows.get(&key).map(Vec::as_slice)
    }

    pub fn get_mut(&mut self, key: u64) -> Option<&mut [f32]> {
        self.rows.get_mut(&key).map(Vec::as_mut_slice)
    }

    /// The row of `key`, created from `init` when new and the table holds fewer than
    /// `max_rows`; `None` when the table is full and the key is new.
    pub fn row_or_insert(
        &mut self,
        key: u64,
        max_rows: usize,
        init: impl FnOnce() -> Vec<f32>,
    ) -> Option<&mut [f32]> {
        if !self.rows.contains_key(&key) {
            if self.rows.len() >= max_rows {
                return None;
            }
            self.rows.insert(key, init());
        }
        self.rows.get_mut(&key).map(Vec::as_mut_slice)
    }

    /// Rows in ascending key order.
    pub fn entries(&self) -> Vec<TableEntry> {
        self.rows
            .iter()
            .map(|(&key, q)| TableEntry { key, q: q.clone() })
            .collect()
    }

    /// A table from file rows; keys must be strictly ascending (as written).
    pub fn from_entries(entries: Vec<TableEntry>) -> crate::Result<Self> {
        let mut rows = BTreeMap::new();
        let mut previous: Option<u64> = None;
        for (i, entry) in entries.into_iter().enumerate() {
            if previous.is_some_and(|p| entry.key <= p) {
                crate::bail!("table[{i}]: key {} is not above the previous key", entry.key);
            }
            if let Some(j) = entry.q.iter().position(|x| !x.is_finite()) {
                crate::bail!("table[{i}].q[{j}] is not a finite number");
            }
            previous = Some(entry.key);
            rows.insert(entry.key, entry.q);
        }
        Ok(Self { rows })
    }

    pub fn iter(&self) -> impl Iterator<Item = (u64, &[f32])> {
        self.rows.iter().map(|(&k, q)| (k, q.as_slice()))
    }
}

/// Index of the largest value (the first on ties); 0 for an empty slice.
pub fn argmax(q: &[f32]) -> usize {
    let mut best = 0;
    for (i, &v) in q.iter().enumerate() {
        if v > q[best] {
            best = i;
        }
    }
    best
}

impl ToJson for TableEntry {
    fn write_json(&self, w: &mut JsonWriter) {
        w.begin_object();
        w.field("key", &self.key);
        w.field("q", &self.q);
        w.end_object();
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use stride_test::stride_test;

    #[stride_test]
    fn rows_are_capped_ordered_and_checked() {
        let mut t = SparseQTable::new();
        assert!(t.row_or_insert(9, 2, || vec![1.0, 2.0]).is_some());
        assert!(t.row_or_insert(3, 2, || vec![0.5]).is_some());
        assert!(t.row_or_insert(5, 2, || vec![0.0]).is_none(), "full");
        t.row_or_insert(9, 2, || vec![7.0]).unwrap()[0] = 4.0;
        let e = t.entries();
        assert_eq!(e.iter().map(|r| r.key).collect::<Vec<_>>(), vec![3, 9]);
        assert_eq!(e[1].q, vec![4.0, 2.0]);
        assert_eq!(SparseQTable::from_entries(e.clone()).unwrap(), t);
        let reversed: Vec<TableEntry> = e.into_iter().rev().collect();
        assert!(SparseQTable::from_entries(reversed)
            .unwrap_err()
            .message()
            .contains("not above"));
        assert_eq!(argmax(&[1.0, 3.0, 3.0, 2.0]), 1);
        assert_eq!(argmax(&[]), 0);
    }
}
