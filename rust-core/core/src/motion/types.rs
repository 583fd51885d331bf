//! The interval and neighbour types of the motion database (paper §3.2.1): what an interval is,
//! which feet it starts on, and a successor with its equation (2) cost and equation (3) weight.
//! Types only, with their JSON forms, so that the interval detection and the neighbour search
//! can name them without depending on the database that uses them.

use serde::Serialize;
use serde_json::Value;

use crate::io::json_path::JsonPath;
use crate::io::json_reader::{variant_index, FromJson, JsonObject};
use crate::io::json_writer::{JsonWriter, ToJson};

/// Which feet are on the ground at the start of an interval.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize)]
#[serde(rename_all = "snake_case")]
pub enum ContactPhase {
    LeftStance,
    RightStance,
    DoubleSupport,
    Flight,
}

/// Which way an interval travels relative to the way the character faces (the hips' forward
/// axis): measured from the root's ground displacement in the heading frame (`motion/classify.rs`).
/// A step that hardly travels (a turn in place) counts as forward.
#[derive(Debug, Clone, Copy, Default, PartialEq, Eq, Serialize)]
#[serde(rename_all = "snake_case")]
pub enum Travel {
    #[default]
    Forward,
    Backward,
    Left,
    Right,
}

impl Travel {
    pub const NAMES: [&'static str; 4] = ["forward", "backward", "left", "right"];

    pub fn name(self) -> &'static str {
        Travel::NAMES[self as usize]
    }

    pub fn is_forward(&self) -> bool {
        *self == Travel::Forward
    }

    /// The share of the interval's speed that carries the character the way it faces:
    /// 1 forward, -1 backward, 0 sideways.
    #[inline(always)]
    pub fn forward_sign(self) -> f64 {
        match self {
            Travel::Forward => 1.0,
            Travel::Backward => -1.0,
            Travel::Left | Travel::Right => 0.0,
        }
    }
}

/// A possible successor of an interval: its id, the equation (2) cost of the switch and the
/// equation (3) weight `W_n = 1 - cost_n / sum_i cost_i`.
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub struct Neighbor {
    pub id: usize,
    pub cost: f64,
    pub weight: f64,
}

/// A short segment of a clip between two foot plants.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct Interval {
    pub id: usize,
    /// Index into [`MotionDb::clips`].
    pub clip: usize,
    /// Start and end in seconds within the clip.
    pub start: f64,
    pub end: f64,
    pub contact: ContactPhase,
    /// Mean ground speed over the interval, m/s.
    pub speed: f64,
    /// Mean turn rate, deg/s, positive = left.
    pub turn_rate: f64,
    /// Heading change from start to end, degrees, positive = left.
    pub heading_change: f64,
    /// Direction of travel relative to the facing; JSON field `travel`, absent = forward (so
    /// databases written before it read as they were meant).
    #[serde(skip_serializing_if = "Travel::is_forward")]
    pub travel: Travel,
    /// Successors, nearest (lowest cost) first; never the interval itself.
    pub neighbors: Vec<Neighbor>,
}

impl Interval {
    pub fn duration(&self) -> f64 {
        self.end - self.start
    }

    /// Ground speed the way the character faces, m/s: `speed` forward, `-speed` backward, 0
    /// for a strafe. What a forward command compares with.
    #[inline(always)]
    pub fn forward_speed(&self) -> f64 {
        self.speed * self.travel.forward_sign()
    }
}

impl FromJson for ContactPhase {
    fn from_json(value: &Value, at: &JsonPath) -> crate::Result<Self> {
        let all = [
            ContactPhase::LeftStance,
            ContactPhase::RightStance,
            ContactPhase::DoubleSupport,
            ContactPhase::Flight,
        ];
        Ok(all[variant_index(
            value,
            at,
            &["left_stance", "right_stance", "double_support", "flight"],
        )?])
    }
}

impl FromJson for Travel {
    fn from_json(value: &Value, at: &JsonPath) -> crate::Result<Self> {
        let all = [Travel::Forward, Travel::Backward, Travel::Left, Travel::Right];
        Ok(all[variant_index(value, at, &Travel::NAMES)?])
    }
}

impl ToJson for Travel {
    fn write_json(&self, w: &mut JsonWriter) {
        w.str(self.name());
    }
}

impl FromJson for Neighbor {
    fn from_json(value: &Value, at: &JsonPath) -> crate::Result<Self> {
        let o = JsonObject::new(value, at)?;
        Ok(Neighbor {
            id: o.field("id")?,
            cost: o.field("cost")?,
            weight: o.field("weight")?,
        })
    }
}

impl FromJson for Interval {
    fn from_json(value: &Value, at: &JsonPath) -> crate::Result<Self> {
        let o = JsonObject::new(value, at)?;
        Ok(Interval {
            id: o.field("id")?,
            clip: o.field("clip")?,
            start: o.field("start")?,
            end: o.field("end")?,
            contact: o.field("contact")?,
            speed: o.field("speed")?,
            turn_rate: o.field("turn_rate")?,
            heading_change: o.field("heading_change")?,
            travel: o.field_or("travel", Travel::Forward)?,
            neighbors: o.field("neighbors")?,
        })
    }
}

impl ToJson for ContactPhase {
    fn write_json(&self, w: &mut JsonWriter) {
        w.str(match self {
            ContactPhase::LeftStance => "left_stance",
            ContactPhase::RightStance => "right_stance",
            ContactPhase::DoubleSupport => "double_support",
            ContactPhase::Flight => "flight",
        });
    }
}

impl ToJson for Neighbor {
    fn write_json(&self, w: &mut JsonWriter) {
        w.begin_object();
        w.field("id", &self.id);
        w.field("cost", &self.cost);
        w.field("weight", &self.weight);
        w.end_object();
    }
}

impl ToJson for Interval {
    fn write_json(&self, w: &mut JsonWriter) {
        w.begin_object();
        w.field("id", &self.id);
        w.field("clip", &self.clip);
        w.field("start", &self.start);
        w.field("end", &self.end);
        w.field("contact", &self.contact);
        w.field("speed", &self.speed);
        w.field("turn_rate", &self.turn_rate);
        w.field("heading_change", &self.heading_change);
        if self.travel != Travel::Forward {
            w.field("travel", &self.travel);
        }
        w.field("neighbors", &self.neighbors);
        w.end_object();
    }
}
