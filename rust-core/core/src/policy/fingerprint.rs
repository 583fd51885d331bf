//! A fingerprint of the parts of a motion database a policy depends on (the intervals, their
//! motion parameters and their neighbour lists), so a policy trained on one database is never
//! silently used with another.

use crate::motion::database::MotionDb;

/// FNV-1a (64 bit) over a canonical byte encoding: integers and `f64::to_bits` in little-endian
/// order, the same on every target. Written as `fnv1a64:` + 16 hex digits.
pub fn db_fingerprint(db: &MotionDb) -> String {
    let mut h = Fnv1a::new();
    h.u64(db.intervals.len() as u64);
    for interval in &db.intervals {
        h.u64(interval.id as u64);
        h.u64(interval.clip as u64);
        for x in [
            interval.start,
            interval.end,
            interval.speed,
            interval.turn_rate,
            interval.heading_change,
        ] {
            h.f64(x);
        }
        // Only a direction other than forward is hashed, so that databases written before
        // intervals had one keep their fingerprint (and their policies).
        if interval.travel != crate::motion::types::Travel::Forward {
            h.u64(interval.travel as u64);
        }
        h.u64(interval.neighbors.len() as u64);
        for nb in &interval.neighbors {
            h.u64(nb.id as u64);
            h.f64(nb.cost);
            h.f64(nb.weight);
        }
    }
    format!("fnv1a64:{:016x}", h.0)
}

/// FNV-1a (64 bit) of a byte string.
pub fn fnv1a64(bytes: &[u8]) -> u64 {
    let mut h = Fnv1a::new();
    h.bytes(bytes);
    h.0
}

struct Fnv1a(u64);

impl Fnv1a {
    fn new() -> Self {
        Self(0xcbf2_9ce4_8422_2325)
    }

    fn bytes(&mut self, bytes: &[u8]) {
        for &b in bytes {
            self.0 ^= u64::from(b);
            self.0 = self.0.wrapping_mul(0x0000_0100_0000_01b3);
        }
    }

    fn u64(&mut self, x: u64) {
        self.bytes(&x.to_le_bytes());
    }

    fn f64(&mut self, x: f64) {
        // -0.0 and 0.0 describe the same motion; hash them alike.
        let x = if x == 0.0 { 0.0 } else { x };
        self.u64(x.to_bits());
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::motion::synthetic_db::synthetic_db;
    use stride_test::stride_test;

    #[stride_test]
    fn fnv_matches_the_reference_vector() {
        let mut h = Fnv1a::new();
        h.bytes(b"a");
        assert_eq!(h.0, 0xaf63_dc4c_8601_ec8c);
    }

    #[stride_test]
    fn any_change_to_the_intervals_changes_the_fingerprint() {
        let db = synthetic_db(4, 3, 3, 1);
        let base = db_fingerprint(&db);
        assert_eq!(base, db_fingerprint(&db.clone()));
        let mut speed = db.clone();
        speed.intervals[5].speed += 1e-9;
        assert_ne!(base, db_fingerprint(&speed));
        let mut neighbor = db.clone();
        neighbor.intervals[2].neighbors.swap(0, 1);
        assert_ne!(base, db_fingerprint(&neighbor));
        let mut fewer = db;
        fewer.intervals.pop();
        assert_ne!(base, db_fingerprint(&fewer));
    }
}
