//! The optional import manifest: per-clip facts a file does not carry (speed of an in-place
//! clip, turn rate, looping, hand-picked interval cut times) and database parameters.
//! Schema: `docs/schemas/stride-motion-db.schema.json` (`$defs/manifest`).

use std::collections::BTreeMap;

use serde::Serialize;
use serde_json::Value;

use super::classify::ClipClass;
use crate::io::json_path::JsonPath;
use crate::io::json_reader::{FromJson, JsonObject};
use crate::io::json_writer::{JsonWriter, ToJson};

/// What is known about one clip. Every field is optional; what is given wins over what the
/// file says (glTF `extras`) and over what is inferred.
#[derive(Debug, Clone, Default, PartialEq, Serialize)]
pub struct ClipManifest {
    /// Ground speed, m/s: replaces the root motion with straight motion at this speed.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub speed: Option<f64>,
    /// Turn rate, deg/s, positive = left (used with `speed`).
    #[serde(skip_serializing_if = "Option::is_none")]
    pub turn_rate: Option<f64>,
    #[serde(rename = "loop", skip_serializing_if = "Option::is_none")]
    pub looping: Option<bool>,
    /// Interval cut times, seconds, increasing: replaces automatic detection.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub cuts: Option<Vec<f64>>,
    /// Leave the clip out of the database.
    #[serde(skip_serializing_if = "std::ops::Not::not")]
    pub skip: bool,
    /// The clip's class, replacing the measured one (`motion/classify.rs`).
    #[serde(skip_serializing_if = "Option::is_none")]
    pub class: Option<ClipClass>,
    /// Keep (`true`) or leave out (`false`) the clip whatever its class and direction; by
    /// default forward locomotion and turns are kept, everything else is left out.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub include: Option<bool>,
}

#[derive(Debug, Clone, Default, PartialEq, Serialize)]
pub struct Manifest {
    pub clips: BTreeMap<String, ClipManifest>,
    /// Use only the clips listed in `clips`.
    #[serde(skip_serializing_if = "std::ops::Not::not")]
    pub only_listed: bool,
    /// Joint weight overrides for equation (1), by joint name.
    #[serde(skip_serializing_if = "BTreeMap::is_empty")]
    pub joint_weights: BTreeMap<String, f64>,
    /// Weight of the root position term of equation (1), per metre.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub root_weight: Option<f64>,
    /// Crossfade duration, seconds.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub transition_time: Option<f64>,
    /// Resampling frame rate, frames per second.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub fps: Option<f64>,
}

impl FromJson for ClipManifest {
    fn from_json(value: &Value, at: &JsonPath) -> crate::Result<Self> {
        let o = JsonObject::strict(
            value,
            at,
            &["speed", "turn_rate", "loop", "cuts", "skip", "class", "include"],
        )?;
        Ok(ClipManifest {
            speed: o.field_or_default("speed")?,
            turn_rate: o.field_or_default("turn_rate")?,
            looping: o.field_or_default("loop")?,
            cuts: o.field_or_default("cuts")?,
            skip: o.field_or_default("skip")?,
            class: o.field_or_default("class")?,
            include: o.field_or_default("include")?,
        })
    }
}

impl FromJson for Manifest {
    fn from_json(value: &Value, at: &JsonPath) -> crate::Result<Self> {
        Manifest::from_json_value(value, at)
    }
}

impl Manifest {
    fn from_json_value(value: &Value, at: &JsonPath) -> crate::Result<Manifest> {
        let o = JsonObject::strict(
            value,
            at,
            &[
                "clips",
                "only_listed",
                "joint_weights",
                "root_weight",
                "transition_time",
                "fps",
            ],
        )?;
        Ok(Manifest {
            clips: o.field_or_default("clips")?,
            only_listed: o.field_or_default("only_listed")?,
            joint_weights: o.field_or_default("joint_weights")?,
            root_weight: o.field_or_default("root_weight")?,
            transition_time: o.field_or_default("transition_time")?,
            fps: o.field_or_default("fps")?,
        })
    }

    pub fn from_json(text: &str) -> crate::Result<Manifest> {
        let value = crate::io::json_reader::parse_value(text, "manifest")?;
        let m = Manifest::from_json_value(&value, &JsonPath::root("manifest"))?;
        m.validate()?;
        Ok(m)
    }

    pub fn validate(&self) -> crate::Result<()> {
        let finite = |v: Option<f64>, what: &str| -> crate::Result<()> {
            match v {
                Some(x) if !x.is_finite() => crate::bail!("manifest: {what} is not a finite number"),
                _ => Ok(()),
            }
        };
        for (name, c) in &self.clips {
            finite(c.speed, &format!("clips.{name}.speed"))?;
            finite(c.turn_rate, &format!("clips.{name}.turn_rate"))?;
            if let Some(s) = c.speed {
                if s < 0.0 {
                    crate::bail!("manifest: clips.{name}.speed {s} is negative");
                }
            }
            if let Some(cuts) = &c.cuts {
                if cuts.len() < 2 {
                    crate::bail!("manifest: clips.{name}.cuts needs at least two times (one interval)");
                }
                if cuts.iter().any(|t| !t.is_finite() || *t < 0.0) || cuts.windows(2).any(|w| w[1] <= w[0]) {
                    crate::bail!("manifest: clips.{name}.cuts must be non-negative and strictly increasing");
                }
            }
        }
        for (name, w) in &self.joint_weights {
            if !(w.is_finite() && *w >= 0.0) {
                crate::bail!("manifest: joint_weights.{name} = {w} must be a non-negative number");
            }
        }
        finite(self.root_weight, "root_weight")?;
        if let Some(t) = self.transition_time {
            if !(t.is_finite() && (0.0..=5.0).contains(&t)) {
                crate::bail!("manifest: transition_time {t} must be between 0 and 5 seconds");
            }
        }
        if let Some(f) = self.fps {
            if !(f.is_finite() && (1.0..=480.0).contains(&f)) {
                crate::bail!("manifest: fps {f} must be between 1 and 480");
            }
        }
        Ok(())
    }
}

impl ToJson for ClipManifest {
    fn write_json(&self, w: &mut JsonWriter) {
        w.begin_object();
        w.field_if_some("speed", &self.speed);
        w.field_if_some("turn_rate", &self.turn_rate);
        w.field_if_some("loop", &self.looping);
        w.field_if_some("cuts", &self.cuts);
        if self.skip {
            w.field("skip", &self.skip);
        }
        w.field_if_some("class", &self.class);
        w.field_if_some("include", &self.include);
        w.end_object();
    }
}

impl ToJson for Manifest {
    fn write_json(&self, w: &mut JsonWriter) {
        w.begin_object();
        w.field("clips", &self.clips);
        if self.only_listed {
            w.field("only_listed", &self.only_listed);
        }
        if !self.joint_weights.is_empty() {
            w.field("joint_weights", &self.joint_weights);
        }
        w.field_if_some("root_weight", &self.root_weight);
        w.field_if_some("transition_time", &self.transition_time);
        w.field_if_some("fps", &self.fps);
        w.end_object();
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use stride_test::stride_test;

    fn error_of(text: &str) -> String {
        Manifest::from_json(text).unwrap_err().message().to_string()
    }

    #[stride_test]
    fn a_manifest_reads_and_round_trips() {
        let text = r#"{"clips": {"walk": {"speed": 1.2, "loop": true, "cuts": [0.5, 1.0]}, "idle": {"skip": true},
            "back": {"include": true}, "wave": {"class": "action", "include": false}},
            "only_listed": true, "joint_weights": {"hips": 2}, "root_weight": 0.5, "fps": 30}"#;
        let m = Manifest::from_json(text).unwrap();
        assert_eq!(m.clips["walk"].speed, Some(1.2));
        assert_eq!(m.clips["walk"].looping, Some(true));
        assert_eq!(m.clips["walk"].cuts.as_deref(), Some(&[0.5, 1.0][..]));
        assert!(m.clips["idle"].skip && m.only_listed);
        assert_eq!(
            (m.clips["back"].include, m.clips["back"].class),
            (Some(true), None)
        );
        assert_eq!(
            (m.clips["wave"].include, m.clips["wave"].class),
            (Some(false), Some(ClipClass::Action))
        );
        assert_eq!(m.joint_weights["hips"], 2.0);
        assert_eq!(
            (m.root_weight, m.transition_time, m.fps),
            (Some(0.5), None, Some(30.0))
        );
        let again = Manifest::from_json(&serde_json::to_string(&m).unwrap()).unwrap();
        assert_eq!(again, m);
        assert_eq!(Manifest::from_json("{}").unwrap(), Manifest::default());
    }

    #[stride_test]
    fn manifest_errors_name_the_field() {
        assert!(error_of(r#"{"clips": {"walk": {"class": "dance"}}}"#)
            .starts_with("manifest.clips.walk.class: unknown variant `dance`, expected one of `idle`"));
        assert!(error_of(r#"{"clips": {"walk": {"pace": 1}}}"#)
            .starts_with("manifest.clips.walk: unknown field `pace`, expected one of `speed`"));
        assert_eq!(
            error_of(r#"{"clips": {"walk": {"speed": "fast"}}}"#),
            "manifest.clips.walk.speed: expected a number, found a string"
        );
        assert_eq!(
            error_of(r#"{"clips": {"walk": {"cuts": [0.5, null]}}}"#),
            "manifest.clips.walk.cuts[1]: expected a number, found null"
        );
        assert_eq!(
            error_of(r#"{"only_listed": 1}"#),
            "manifest.only_listed: expected true or false, found a number"
        );
        assert!(error_of(r#"{"fsp": 30}"#).starts_with("manifest: unknown field `fsp`"));
        assert_eq!(error_of("[]"), "manifest: expected an object, found an array");
        assert!(error_of(r#"{"clips": "#).starts_with("manifest: not valid JSON (the file looks truncated)"));
    }
}
