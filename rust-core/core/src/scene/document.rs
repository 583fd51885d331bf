//! The scene document shared by the CLI, the experiments and the page's share links
//! (`docs/schemas/stride-scene.schema.json`). Ground-plane coordinates `[x, y]` in metres.

use glam::DVec2;
use serde::Serialize;

use crate::geometry::Shape;
use serde_json::Value;

use crate::io::json_path::JsonPath;
use crate::io::json_reader::{elements, variant_index, FromJson, JsonObject};
use crate::io::json_writer::{JsonWriter, ToJson};
use crate::scene::planner_choice::{ChooserKind, PlannerChoice, PlannerSystem};

pub const SCENE_VERSION: u32 = 1;
/// Most obstacles a scene may hold (the page and the CLI stay responsive below this).
pub const MAX_OBSTACLES: usize = 500;
/// Most extra agents a scene may hold (besides `agent`).
pub const MAX_AGENTS: usize = 2000;
/// Most vertices of one polygon obstacle.
pub const MAX_POLYGON_POINTS: usize = 64;
/// Largest coordinate magnitude, m: keeps grids and path searches finite and sane.
pub const MAX_COORDINATE: f64 = 1.0e5;

#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct AgentStart {
    pub position: [f64; 2],
    pub heading_deg: f64,
}

#[derive(Debug, Clone, PartialEq, Serialize)]
#[serde(tag = "shape", rename_all = "snake_case")]
pub enum Obstacle {
    Box {
        center: [f64; 2],
        /// Full extents along the box's own x and y axes.
        size: [f64; 2],
        rotation_deg: f64,
    },
    Cylinder {
        center: [f64; 2],
        radius: f64,
    },
    /// A convex polygon, vertices in either winding.
    Polygon {
        points: Vec<[f64; 2]>,
    },
}

impl Obstacle {
    /// The outline of a validated scene obstacle (errors only for a polygon that is not convex,
    /// which a validated scene excludes).
    pub fn shape(&self) -> crate::Result<Shape> {
        Ok(match self {
            Obstacle::Box {
                center,
                size,
                rotation_deg,
            } => Shape::oriented_box(DVec2::from(*center), DVec2::from(*size), *rotation_deg),
            Obstacle::Cylinder { center, radius } => Shape::circle(DVec2::from(*center), *radius),
            Obstacle::Polygon { points } => {
                let pts: Vec<DVec2> = points.iter().map(|p| DVec2::from(*p)).collect();
                Shape::Polygon(crate::geometry::ConvexPolygon::new(&pts)?)
            }
        })
    }
}

/// One more agent, with its own goal.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct AgentSpec {
    pub position: [f64; 2],
    pub heading_deg: f64,
    pub goal: [f64; 2],
}

/// Optional planner settings; absent fields take the planner's defaults.
#[derive(Debug, Clone, Default, PartialEq, Serialize)]
pub struct PlannerSettings {
    /// Radius of the agents' disks (capsules seen from above), m.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub agent_radius: Option<f64>,
    /// Half angle of the forward sector in which obstacles are avoided, degrees.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub sector_half_angle_deg: Option<f64>,
    /// How far obstacles are seen, m.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub sensing_range: Option<f64>,
    /// An FLL engine to use instead of the shipped `layered_nav.fll` (the text itself).
    #[serde(skip_serializing_if = "Option::is_none")]
    pub engine_fll: Option<String>,
    /// Which planner walks ([`PlannerChoice`]): `stride` (absent) or `paper`; the helpers
    /// below default to on for `stride`, off for `paper`.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub system: Option<PlannerSystem>,
    #[serde(skip_serializing_if = "Option::is_none")]
    pub navigation_field: Option<bool>,
    #[serde(skip_serializing_if = "Option::is_none")]
    pub lookahead: Option<bool>,
    #[serde(skip_serializing_if = "Option::is_none")]
    pub progress_choice: Option<bool>,
    /// `policy` (absent), `greedy` or `random`.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub chooser: Option<ChooserKind>,
}

impl PlannerSettings {
    /// The planner choice these settings say (absent fields: the system's defaults).
    pub fn choice(&self) -> PlannerChoice {
        PlannerChoice::resolve(
            self.system,
            self.navigation_field,
            self.lookahead,
            self.progress_choice,
            self.chooser,
        )
    }
}

#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct Scene {
    pub version: u32,
    pub seed: u64,
    pub agent: AgentStart,
    pub goal: [f64; 2],
    pub obstacles: Vec<Obstacle>,
    /// More agents besides `agent` (crowd scenes); each is an obstacle to the others.
    #[serde(skip_serializing_if = "Vec::is_empty")]
    pub agents: Vec<AgentSpec>,
    #[serde(skip_serializing_if = "Option::is_none")]
    pub planner: Option<PlannerSettings>,
}

impl Scene {
    /// The scene of the agents `specs` among `obstacles`: the first is the scene's own `agent`
    /// (and `goal`), the rest its crowd; no planner settings. `specs` must not be empty.
    pub fn of_agents(mut specs: Vec<AgentSpec>, obstacles: Vec<Obstacle>, seed: u64) -> Scene {
        let first = specs.remove(0);
        Scene {
            version: SCENE_VERSION,
            seed,
            agent: AgentStart {
                position: first.position,
                heading_deg: first.heading_deg,
            },
            goal: first.goal,
            obstacles,
            agents: specs,
            planner: None,
        }
    }

    /// Parses and validates a scene, naming the offending field on error.
    pub fn from_json(text: &str) -> crate::Result<Scene> {
        let value = crate::io::json_reader::parse_value(text, "scene")?;
        let scene = Scene::from_json_value(&value, &JsonPath::root("scene"))?;
        scene.validate()?;
        Ok(scene)
    }

    pub fn to_json(&self) -> String {
        JsonWriter::to_string(self)
    }

    /// Which planner walks this scene: `planner`'s choice, Stride's walk without one.
    pub fn planner_choice(&self) -> PlannerChoice {
        self.planner
            .as_ref()
            .map_or_else(PlannerChoice::default, PlannerSettings::choice)
    }

    /// Pretty-printed JSON (the preset scene files).
    pub fn to_json_pretty(&self) -> String {
        JsonWriter::to_string_pretty(self)
    }

    pub fn validate(&self) -> crate::Result<()> {
        if self.version != SCENE_VERSION {
            crate::bail!(
                "scene.version: {} is not supported (expected {SCENE_VERSION})",
                self.version
            );
        }
        check_point(&self.agent.position, "scene.agent.position")?;
        check_finite(self.agent.heading_deg, "scene.agent.heading_deg")?;
        check_point(&self.goal, "scene.goal")?;
        if self.obstacles.len() > MAX_OBSTACLES {
            crate::bail!(
                "scene.obstacles: {} obstacles is more than the maximum {MAX_OBSTACLES}",
                self.obstacles.len()
            );
        }
        if self.agents.len() > MAX_AGENTS {
            crate::bail!(
                "scene.agents: {} agents is more than the maximum {MAX_AGENTS}",
                self.agents.len()
            );
        }
        for (i, agent) in self.agents.iter().enumerate() {
            check_point(&agent.position, &format!("scene.agents[{i}].position"))?;
            check_finite(agent.heading_deg, &format!("scene.agents[{i}].heading_deg"))?;
            check_point(&agent.goal, &format!("scene.agents[{i}].goal"))?;
        }
        if let Some(planner) = &self.planner {
            check_optional_positive(planner.agent_radius, "scene.planner.agent_radius")?;
            check_optional_positive(planner.sensing_range, "scene.planner.sensing_range")?;
            check_optional_positive(
                planner.sector_half_angle_deg,
                "scene.planner.sector_half_angle_deg",
            )?;
            if let Some(a) = planner.sector_half_angle_deg {
                if a > 180.0 {
                    crate::bail!("scene.planner.sector_half_angle_deg: {a} is more than 180");
                }
            }
        }
        for (i, obstacle) in self.obstacles.iter().enumerate() {
            let place = format!("scene.obstacles[{i}]");
            match obstacle {
                Obstacle::Box {
                    center,
                    size,
                    rotation_deg,
                } => {
                    check_point(center, &format!("{place}.center"))?;
                    for (axis, s) in size.iter().enumerate() {
                        if !(s.is_finite() && *s > 0.0) {
                            crate::bail!("{place}.size[{axis}]: {s} must be a positive number");
                        }
                    }
                    check_finite(*rotation_deg, &format!("{place}.rotation_deg"))?;
                }
                Obstacle::Cylinder { center, radius } => {
                    check_point(center, &format!("{place}.center"))?;
                    if !(radius.is_finite() && *radius > 0.0) {
                        crate::bail!("{place}.radius: {radius} must be a positive number");
                    }
                }
                Obstacle::Polygon { points } => {
                    if points.len() > MAX_POLYGON_POINTS {
                        crate::bail!(
                            "{place}.points: {} vertices is more than the maximum {MAX_POLYGON_POINTS}",
                            points.len()
                        );
                    }
                    for (k, p) in points.iter().enumerate() {
                        check_point(p, &format!("{place}.points[{k}]"))?;
                    }
                    let pts: Vec<glam::DVec2> = points.iter().map(|p| glam::DVec2::from(*p)).collect();
                    crate::geometry::ConvexPolygon::new(&pts)
                        .map_err(|e| e.context(format!("{place}.points")))?;
                }
            }
        }
        Ok(())
    }
}

fn check_finite(v: f64, place: &str) -> crate::Result<()> {
    if !v.is_finite() {
        crate::bail!("{place}: {v} is not a finite number");
    }
    Ok(())
}

fn check_point(p: &[f64; 2], place: &str) -> crate::Result<()> {
    for (axis, v) in p.iter().enumerate() {
        check_finite(*v, &format!("{place}[{axis}]"))?;
        if v.abs() > MAX_COORDINATE {
            crate::bail!("{place}[{axis}]: {v} is farther than {MAX_COORDINATE} m from the origin");
        }
    }
    Ok(())
}

fn check_optional_positive(v: Option<f64>, place: &str) -> crate::Result<()> {
    match v {
        Some(v) if !(v.is_finite() && v > 0.0) => crate::bail!("{place}: {v} must be a positive number"),
        _ => Ok(()),
    }
}

/// A list member of the scene (absent or `null` for none), read element by element so that an
/// error names the element (`scene.obstacles[3]: unknown variant `cone``), after checking its
/// length so that an oversized scene is refused before it is read.
fn list<T: FromJson>(scene: &JsonObject, key: &str, max: usize) -> crate::Result<Vec<T>> {
    match scene.get(key) {
        None | Some(Value::Null) => Ok(Vec::new()),
        Some(value) => {
            let at = scene.path().key(key);
            let count = elements(value, &at)?.len();
            if count > max {
                return Err(at.error(format_args!("{count} entries is more than the maximum {max}")));
            }
            Vec::<T>::from_json(value, &at)
        }
    }
}

impl Scene {
    fn from_json_value(value: &Value, at: &JsonPath) -> crate::Result<Scene> {
        let o = JsonObject::strict(
            value,
            at,
            &[
                "version",
                "seed",
                "agent",
                "goal",
                "obstacles",
                "agents",
                "planner",
            ],
        )?;
        Ok(Scene {
            version: o.field("version")?,
            seed: o.field_or_default("seed")?,
            agent: o.field("agent")?,
            goal: o.field("goal")?,
            obstacles: list(&o, "obstacles", MAX_OBSTACLES)?,
            agents: list(&o, "agents", MAX_AGENTS)?,
            planner: o.field_or_default("planner")?,
        })
    }
}

impl FromJson for AgentStart {
    fn from_json(value: &Value, at: &JsonPath) -> crate::Result<Self> {
        let o = JsonObject::strict(value, at, &["position", "heading_deg"])?;
        Ok(AgentStart {
            position: o.field("position")?,
            heading_deg: o.field_or_default("heading_deg")?,
        })
    }
}

impl FromJson for Obstacle {
    fn from_json(value: &Value, at: &JsonPath) -> crate::Result<Self> {
        let shape = JsonObject::new(value, at)?.field::<Value>("shape")?;
        match variant_index(&shape, &at.key("shape"), &["box", "cylinder", "polygon"])? {
            0 => {
                let o = JsonObject::strict(value, at, &["shape", "center", "size", "rotation_deg"])?;
                Ok(Obstacle::Box {
                    center: o.field("center")?,
                    size: o.field("size")?,
                    rotation_deg: o.field_or_default("rotation_deg")?,
                })
            }
            1 => {
                let o = JsonObject::strict(value, at, &["shape", "center", "radius"])?;
                Ok(Obstacle::Cylinder {
                    center: o.field("center")?,
                    radius: o.field("radius")?,
                })
            }
            _ => {
                let o = JsonObject::strict(value, at, &["shape", "points"])?;
                Ok(Obstacle::Polygon {
                    points: o.field("points")?,
                })
            }
        }
    }
}

impl FromJson for AgentSpec {
    fn from_json(value: &Value, at: &JsonPath) -> crate::Result<Self> {
        let o = JsonObject::strict(value, at, &["position", "heading_deg", "goal"])?;
        Ok(AgentSpec {
            position: o.field("position")?,
            heading_deg: o.field_or_default("heading_deg")?,
            goal: o.field("goal")?,
        })
    }
}

impl FromJson for PlannerSettings {
    fn from_json(value: &Value, at: &JsonPath) -> crate::Result<Self> {
        let o = JsonObject::strict(
            value,
            at,
            &[
                "agent_radius",
                "sector_half_angle_deg",
                "sensing_range",
                "engine_fll",
                "system",
                "navigation_field",
                "lookahead",
                "progress_choice",
                "chooser",
            ],
        )?;
        Ok(PlannerSettings {
            agent_radius: o.field_or_default("agent_radius")?,
            sector_half_angle_deg: o.field_or_default("sector_half_angle_deg")?,
            sensing_range: o.field_or_default("sensing_range")?,
            engine_fll: o.field_or_default("engine_fll")?,
            system: o.field_or_default("system")?,
            navigation_field: o.field_or_default("navigation_field")?,
            lookahead: o.field_or_default("lookahead")?,
            progress_choice: o.field_or_default("progress_choice")?,
            chooser: o.field_or_default("chooser")?,
        })
    }
}

impl ToJson for AgentStart {
    fn write_json(&self, w: &mut JsonWriter) {
        w.begin_object();
        w.field("position", &self.position);
        w.field("heading_deg", &self.heading_deg);
        w.end_object();
    }
}

/// Tagged by `shape`, the tag first (as serde's internally tagged enums).
impl ToJson for Obstacle {
    fn write_json(&self, w: &mut JsonWriter) {
        w.begin_object();
        match self {
            Obstacle::Box {
                center,
                size,
                rotation_deg,
            } => {
                w.field("shape", "box");
                w.field("center", center);
                w.field("size", size);
                w.field("rotation_deg", rotation_deg);
            }
            Obstacle::Cylinder { center, radius } => {
                w.field("shape", "cylinder");
                w.field("center", center);
                w.field("radius", radius);
            }
            Obstacle::Polygon { points } => {
                w.field("shape", "polygon");
                w.field("points", points);
            }
        }
        w.end_object();
    }
}

impl ToJson for AgentSpec {
    fn write_json(&self, w: &mut JsonWriter) {
        w.begin_object();
        w.field("position", &self.position);
        w.field("heading_deg", &self.heading_deg);
        w.field("goal", &self.goal);
        w.end_object();
    }
}

impl ToJson for PlannerSettings {
    fn write_json(&self, w: &mut JsonWriter) {
        w.begin_object();
        w.field_if_some("agent_radius", &self.agent_radius);
        w.field_if_some("sector_half_angle_deg", &self.sector_half_angle_deg);
        w.field_if_some("sensing_range", &self.sensing_range);
        w.field_if_some("engine_fll", &self.engine_fll);
        w.field_if_some("system", &self.system);
        w.field_if_some("navigation_field", &self.navigation_field);
        w.field_if_some("lookahead", &self.lookahead);
        w.field_if_some("progress_choice", &self.progress_choice);
        w.field_if_some("chooser", &self.chooser);
        w.end_object();
    }
}

impl ToJson for Scene {
    fn write_json(&self, w: &mut JsonWriter) {
        w.begin_object();
        w.field("version", &self.version);
        w.field("seed", &self.seed);
        w.field("agent", &self.agent);
        w.field("goal", &self.goal);
        w.field("obstacles", &self.obstacles);
        if !self.agents.is_empty() {
            w.field("agents", &self.agents);
        }
        w.field_if_some("planner", &self.planner);
        w.end_object();
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use stride_test::stride_test;

    const ISSUE_EXAMPLE: &str = r#"{"version": 1, "seed": 5, "agent": {"position": [0, 0], "heading_deg": 0}, "goal": [12, 3], "obstacles": [{"shape": "cylinder", "center": [5, 0.5], "radius": 0.6}, {"shape": "box", "center": [8.5, 2], "size": [1, 2.5], "rotation_deg": 35}]}"#;

    fn error_of(text: &str) -> String {
        Scene::from_json(text).unwrap_err().to_string()
    }

    #[stride_test]
    fn the_issue_example_round_trips() {
        let scene = Scene::from_json(ISSUE_EXAMPLE).unwrap();
        assert_eq!(scene.obstacles.len(), 2);
        assert!(scene.agents.is_empty() && scene.planner.is_none());
        let again = Scene::from_json(&scene.to_json()).unwrap();
        assert_eq!(scene, again);
    }

    #[stride_test]
    fn optional_fields_parse() {
        let text = r#"{"version":1,"agent":{"position":[0,0]},"goal":[5,0],
            "obstacles":[{"shape":"polygon","points":[[1,1],[2,1],[1.5,2]]}],
            "agents":[{"position":[1,-3],"heading_deg":90,"goal":[1,3]}],
            "planner":{"agent_radius":0.35,"sensing_range":8}}"#;
        let scene = Scene::from_json(text).unwrap();
        assert_eq!(scene.agents[0].goal, [1.0, 3.0]);
        assert_eq!(scene.planner.as_ref().unwrap().agent_radius, Some(0.35));
        assert_eq!(Scene::from_json(&scene.to_json()).unwrap(), scene);
    }

    #[stride_test]
    fn the_planner_choice_round_trips_and_absent_is_strides_walk() {
        use crate::scene::planner_choice::{ChooserKind, PlannerChoice, PlannerSystem};
        let scene = Scene::from_json(ISSUE_EXAMPLE).unwrap();
        assert_eq!(
            scene.planner_choice(),
            PlannerChoice::system(PlannerSystem::Stride)
        );
        assert!(scene.planner_choice().navigation_field && scene.planner_choice().lookahead);
        let text = r#"{"version":1,"agent":{"position":[0,0]},"goal":[5,0],
            "planner":{"sensing_range":8,"system":"paper","progress_choice":true,"chooser":"random"}}"#;
        let scene = Scene::from_json(text).unwrap();
        assert_eq!(
            scene.planner_choice(),
            PlannerChoice {
                system: PlannerSystem::Paper,
                navigation_field: false,
                lookahead: false,
                progress_choice: true,
                chooser: ChooserKind::Random,
            }
        );
        let written = scene.to_json();
        assert!(
            written.contains(r#""system":"paper","progress_choice":true,"chooser":"random""#),
            "{written}"
        );
        assert_eq!(Scene::from_json(&written).unwrap(), scene);
        // Every combination reads back as it was written.
        for system in PlannerSystem::ALL {
            for chooser in ChooserKind::ALL {
                for bits in 0..8u8 {
                    let mut scene = Scene::from_json(ISSUE_EXAMPLE).unwrap();
                    scene.planner = Some(PlannerSettings {
                        system: Some(system),
                        navigation_field: Some(bits & 1 != 0),
                        lookahead: Some(bits & 2 != 0),
                        progress_choice: Some(bits & 4 != 0),
                        chooser: Some(chooser),
                        ..PlannerSettings::default()
                    });
                    let again = Scene::from_json(&scene.to_json()).unwrap();
                    assert_eq!(again, scene);
                    assert_eq!(again.planner_choice().chooser, chooser);
                    assert_eq!(again.planner_choice().lookahead, bits & 2 != 0);
                }
            }
        }
    }

    #[stride_test]
    fn a_bad_planner_choice_is_refused_naming_the_place() {
        let with = |planner: &str| {
            error_of(&format!(
                r#"{{"version":1,"agent":{{"position":[0,0]}},"goal":[5,0],"planner":{planner}}}"#
            ))
        };
        assert_eq!(
            with(r#"{"chooser":"best"}"#),
            r#"scene.planner.chooser: "best" must be one of policy, greedy, random"#
        );
        assert_eq!(
            with(r#"{"system":"fuzzy"}"#),
            r#"scene.planner.system: "fuzzy" must be one of stride, paper"#
        );
        assert_eq!(
            with(r#"{"chooser":3}"#),
            "scene.planner.chooser: expected a string, found a number"
        );
        let e = with(r#"{"lookahead":"yes"}"#);
        assert!(
            e.starts_with("scene.planner.lookahead: expected true or false"),
            "{e}"
        );
        let e = with(r#"{"navigation_field":1}"#);
        assert!(e.starts_with("scene.planner.navigation_field:"), "{e}");
        let e = with(r#"{"progress":true}"#);
        assert!(e.starts_with("scene.planner: unknown field `progress`"), "{e}");
        let long = with(&format!(r#"{{"chooser":"{}"}}"#, "x".repeat(10_000)));
        assert!(long.len() < 200, "{long}");
    }

    #[stride_test]
    fn errors_name_the_field() {
        let base = |obstacles: &str| {
            format!(r#"{{"version":1,"agent":{{"position":[0,0]}},"goal":[5,0],"obstacles":[{obstacles}]}}"#)
        };
        let e = error_of(&base(
            r#"{"shape":"cylinder","center":[1,1],"radius":1},{"shape":"cone","center":[1,1]}"#,
        ));
        assert!(e.contains("scene.obstacles[1]") && e.contains("cone"), "{e}");
        let e = error_of(&base(r#"{"shape":"box","center":[1,1],"size":[1,-2]}"#));
        assert!(e.contains("scene.obstacles[0].size[1]"), "{e}");
        let e = error_of(&base(
            r#"{"shape":"polygon","points":[[0,0],[2,1],[0,2],[0.5,1]]}"#,
        ));
        assert!(
            e.contains("scene.obstacles[0].points") && e.contains("not convex"),
            "{e}"
        );
        let e = error_of(&base(r#"{"shape":"cylinder","center":[1e300,1],"radius":1}"#));
        assert!(e.contains("scene.obstacles[0].center[0]"), "{e}");
        let e = error_of(
            r#"{"version":1,"agent":{"position":[0,0]},"goal":[5,0],"agents":[{"position":[0,0]}]}"#,
        );
        assert!(e.contains("scene.agents[0]") && e.contains("goal"), "{e}");
        let e = error_of(
            r#"{"version":1,"agent":{"position":[0,0]},"goal":[5,0],"planner":{"agent_radius":-1}}"#,
        );
        assert!(e.contains("scene.planner.agent_radius"), "{e}");
        let e = error_of(r#"{"version":2,"agent":{"position":[0,0]},"goal":[5,0]}"#);
        assert!(e.contains("scene.version"), "{e}");
        let many = vec![r#"{"shape":"cylinder","center":[1,1],"radius":1}"#; MAX_OBSTACLES + 1].join(",");
        let e = error_of(&base(&many));
        assert!(e.contains("scene.obstacles") && e.contains("maximum"), "{e}");
        let e = error_of(&base(
            r#"{"shape":"cylinder","center":[1,1],"radius":1,"height":2}"#,
        ));
        assert!(e.starts_with("scene.obstacles[0]: unknown field `height`"), "{e}");
        let e = error_of(&base(r#"{"center":[1,1],"radius":1}"#));
        assert_eq!(e, "scene.obstacles[0]: missing field `shape`");
        let e = error_of(&base(r#"{"shape":"cylinder","center":[1,"1"],"radius":1}"#));
        assert_eq!(
            e,
            "scene.obstacles[0].center[1]: expected a number, found a string"
        );
        let e = error_of(r#"{"version":1,"agent":{"position":[0,0]},"goal":[5,0],"obstacles":{}}"#);
        assert_eq!(e, "scene.obstacles: expected an array, found an object");
        let e = error_of(r#"{"version":1,"agent":{"position":[0,0]},"goal":[5,0],"wind":3}"#);
        assert!(
            e.starts_with("scene: unknown field `wind`, expected one of `version`"),
            "{e}"
        );
        assert_eq!(
            error_of(r#"{"version":1,"goal":[5,0]}"#),
            "scene: missing field `agent`"
        );
        assert!(error_of("[1,2]").contains("object"));
        assert!(error_of("{").starts_with("scene:"));
        // Non-finite numbers cannot be written in JSON, but a struct built in code can hold one.
        let mut scene = Scene::from_json(ISSUE_EXAMPLE).unwrap();
        scene.goal[1] = f64::NAN;
        assert!(scene
            .validate()
            .unwrap_err()
            .to_string()
            .contains("scene.goal[1]"));
    }
}
