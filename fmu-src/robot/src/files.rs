//! The two files a user writes next to a URDF, for what a URDF does not say:
//!
//! - the **joints file** ([`JointsFile`], format [`JOINTS_FORMAT`]): drive parameters and
//!   limits per joint (stiffness, rotor inertia, friction, controller gains, home, limits),
//!   each overriding a default derived from the robot ([`crate::model::JointParams::derived`]);
//! - the **layout file** ([`LayoutFile`], format [`LAYOUT_FORMAT`]): the accelerometers'
//!   nominal mounting per link, optionally their true mounting, and optionally which links
//!   carry a sensor at all (`mounted`).
//!
//! Both are JSON, or TOML when the file name ends in `.toml` ([`Syntax::of`]). Both are strict:
//! an unknown key, a value of the wrong type, a non-finite or out-of-domain value, a joint or
//! link the robot does not have, or the same joint or link given twice is refused with the
//! file, the joint or link, the field, and the line and column the parser reports. The schemas
//! are in the crate's README.

use std::fmt;
use std::marker::PhantomData;

use kinematics::SensorPose;
use serde::Deserialize;
use serde::de::{self, DeserializeOwned, Deserializer, MapAccess, Visitor};

use crate::model::RobotError;

/// The `format` tag of a joints file.
pub const JOINTS_FORMAT: &str = "qddot-joints/1";
/// The `format` tag of a layout file.
pub const LAYOUT_FORMAT: &str = "qddot-layout/1";

/// The syntax of a joints or layout file.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Syntax {
    /// JSON (any name not ending in `.toml`).
    Json,
    /// TOML (a name ending in `.toml`, in any case).
    Toml,
}

impl Syntax {
    /// The syntax of the file named `file`: TOML for a `.toml` extension, JSON otherwise.
    pub fn of(file: &str) -> Self {
        match std::path::Path::new(file).extension() {
            Some(e) if e.eq_ignore_ascii_case("toml") => Self::Toml,
            _ => Self::Json,
        }
    }
}

fn file_error(file: &str, message: String) -> RobotError {
    RobotError::File {
        file: file.to_string(),
        message,
    }
}

/// 1-based line and column of a byte offset.
fn line_column(text: &str, byte: usize) -> (usize, usize) {
    let before = &text[..text.floor_char_boundary(byte.min(text.len()))];
    let line = before.matches('\n').count() + 1;
    let column = before.rsplit('\n').next().map_or(0, |l| l.chars().count()) + 1;
    (line, column)
}

/// serde_json's message. A nested error (a joint's, a link's) already carries the position
/// where it arose; the outer position serde_json appends again (where the enclosing map ended)
/// is dropped.
fn json_message(e: &serde_json::Error) -> String {
    let s = e.to_string();
    let suffix = format!(" at line {} column {}", e.line(), e.column());
    match s.strip_suffix(&suffix) {
        Some(inner) if inner.contains(" at line ") => inner.to_string(),
        _ => s,
    }
}

/// toml's message, on one line, with the line and column of its span.
fn toml_message(text: &str, e: &toml::de::Error) -> String {
    let message = e.message().trim().replace('\n', "; ");
    match e.span() {
        Some(span) => {
            let (line, column) = line_column(text, span.start);
            format!("{message} at line {line} column {column}")
        }
        None => message,
    }
}

/// Parses `text` as JSON or TOML by the name `file`.
fn parse<T: DeserializeOwned>(text: &str, file: &str) -> Result<T, RobotError> {
    match Syntax::of(file) {
        Syntax::Json => serde_json::from_str(text).map_err(|e| file_error(file, json_message(&e))),
        Syntax::Toml => toml::from_str(text).map_err(|e| file_error(file, toml_message(text, &e))),
    }
}

/// What one entry of a name-keyed section is called in messages.
trait Named {
    const WHAT: &'static str;
}

/// A name-keyed section in the file's order, each entry's errors prefixed with its name, a
/// name given twice refused.
struct Entries<T>(Vec<(String, T)>);

impl<T> Default for Entries<T> {
    fn default() -> Self {
        Self(Vec::new())
    }
}

impl<'de, T: Deserialize<'de> + Named> Deserialize<'de> for Entries<T> {
    fn deserialize<D: Deserializer<'de>>(d: D) -> Result<Self, D::Error> {
        struct V<T>(PhantomData<T>);
        impl<'de, T: Deserialize<'de> + Named> Visitor<'de> for V<T> {
            type Value = Entries<T>;
            fn expecting(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
                write!(f, "a map from {} names to their entries", T::WHAT)
            }
            fn visit_map<A: MapAccess<'de>>(self, mut map: A) -> Result<Self::Value, A::Error> {
                let mut out: Vec<(String, T)> = Vec::new();
                while let Some(key) = map.next_key::<String>()? {
                    if out.iter().any(|(k, _)| *k == key) {
                        return Err(de::Error::custom(format!(
                            "{} {key:?} is given twice",
                            T::WHAT
                        )));
                    }
                    let v = map
                        .next_value::<T>()
                        .map_err(|e| de::Error::custom(format!("{} {key:?}: {e}", T::WHAT)))?;
                    out.push((key, v));
                }
                Ok(Entries(out))
            }
        }
        d.deserialize_map(V(PhantomData))
    }
}

/// A number that must be present when its key is (JSON `null` refused).
fn some_f64<'de, D: Deserializer<'de>>(d: D) -> Result<Option<f64>, D::Error> {
    f64::deserialize(d).map(Some)
}

/// The domain of a joints-file value.
#[derive(Clone, Copy)]
enum Domain {
    Positive,
    NonNegative,
    Finite,
}

impl Domain {
    fn check(self, field: &str, v: f64) -> Result<(), String> {
        let ok = v.is_finite()
            && match self {
                Self::Positive => v > 0.0,
                Self::NonNegative => v >= 0.0,
                Self::Finite => true,
            };
        if ok {
            return Ok(());
        }
        let want = match self {
            Self::Positive => "a finite number > 0",
            Self::NonNegative => "a finite number ≥ 0",
            Self::Finite => "a finite number",
        };
        Err(format!("field `{field}` is {v}, it must be {want}"))
    }
}

macro_rules! joint_overrides {
    ($($(#[doc = $doc:literal])* $field:ident: $domain:ident,)*) => {
        /// The values a joints file gives for one joint (or as `defaults` for all): each
        /// `None` takes the derived default (see the crate's README for the schema).
        #[derive(Debug, Clone, Copy, Default, PartialEq, Deserialize)]
        #[serde(try_from = "RawOverrides")]
        pub struct JointOverrides {
            $($(#[doc = $doc])* pub $field: Option<f64>,)*
        }

        #[derive(Deserialize)]
        #[serde(deny_unknown_fields)]
        struct RawOverrides {
            $(#[serde(default, deserialize_with = "some_f64")] $field: Option<f64>,)*
        }

        impl TryFrom<RawOverrides> for JointOverrides {
            type Error = String;
            fn try_from(r: RawOverrides) -> Result<Self, String> {
                $(if let Some(v) = r.$field {
                    Domain::$domain.check(stringify!($field), v)?;
                })*
                Ok(Self { $($field: r.$field,)* })
            }
        }

        impl JointOverrides {
            /// The keys of a joint's entry.
            pub const FIELDS: &'static [&'static str] = &[$(stringify!($field)),*];

            /// `self`'s values where given, else `fallback`'s.
            pub fn or(self, fallback: &Self) -> Self {
                Self { $($field: self.$field.or(fallback.$field),)* }
            }
        }
    };
}

joint_overrides! {
    /// Joint stiffness `K` \[Nm/rad\], > 0.
    stiffness: Positive,
    /// Modal damping ratio ζ of the joint's spring, ≥ 0.
    damping_ratio: NonNegative,
    /// Rotor inertia \[kg m²\], > 0: link side (reflected), or motor side when `gear_ratio`
    /// is given (then reflected as `N² · rotor_inertia`).
    rotor_inertia: Positive,
    /// Gear ratio `N` (motor turns per joint turn), > 0: only scales `rotor_inertia`.
    gear_ratio: Positive,
    /// Viscous friction `F_v` \[Nm s/rad\], ≥ 0.
    viscous_friction: NonNegative,
    /// Coulomb friction `F_c` \[Nm\], ≥ 0.
    coulomb_friction: NonNegative,
    /// Motor-side PD gain `Kp` \[Nm/rad\], ≥ 0.
    kp: NonNegative,
    /// Motor-side PD gain `Kd` \[Nm s/rad\], ≥ 0.
    kd: NonNegative,
    /// Home (initial) position \[rad\], within the joint's position limits.
    home: Finite,
    /// Velocity limit \[rad/s\], > 0.
    velocity_limit: Positive,
    /// Acceleration limit \[rad/s²\], > 0.
    acceleration_limit: Positive,
    /// Effort (torque) limit \[Nm\], > 0.
    effort_limit: Positive,
}

impl Named for JointOverrides {
    const WHAT: &'static str = "joint";
}

/// `defaults`, its errors prefixed with the section's name.
#[derive(Default)]
struct Defaults(JointOverrides);

impl<'de> Deserialize<'de> for Defaults {
    fn deserialize<D: Deserializer<'de>>(d: D) -> Result<Self, D::Error> {
        JointOverrides::deserialize(d)
            .map(Self)
            .map_err(|e| de::Error::custom(format!("defaults: {e}")))
    }
}

#[derive(Deserialize)]
#[serde(deny_unknown_fields)]
struct RawJointsFile {
    format: String,
    #[serde(default)]
    defaults: Defaults,
    #[serde(default)]
    joints: Entries<JointOverrides>,
}

/// A parsed joints file ([`JOINTS_FORMAT`]).
#[derive(Debug, Clone, PartialEq, Default)]
pub struct JointsFile {
    /// Values for every joint that does not give its own.
    pub defaults: JointOverrides,
    /// Per joint (by URDF joint name), in the file's order.
    pub joints: Vec<(String, JointOverrides)>,
}

impl JointsFile {
    /// Parses a joints file (`file` names it in errors and chooses the syntax).
    ///
    /// # Errors
    /// Malformed JSON/TOML, a wrong `format`, an unknown key, a value out of its domain, a
    /// joint given twice.
    pub fn parse(text: &str, file: &str) -> Result<Self, RobotError> {
        let raw: RawJointsFile = parse(text, file)?;
        if raw.format != JOINTS_FORMAT {
            return Err(file_error(
                file,
                format!(
                    "format {:?} is not {JOINTS_FORMAT:?} (a joints file)",
                    raw.format
                ),
            ));
        }
        Ok(Self {
            defaults: raw.defaults.0,
            joints: raw.joints.0,
        })
    }

    /// The values for each of the joints `names` (joint 1..n): its own entry over
    /// `defaults`.
    ///
    /// # Errors
    /// An entry naming no joint of the chain.
    pub fn for_joints(
        &self,
        names: &[String],
        file: &str,
    ) -> Result<Vec<JointOverrides>, RobotError> {
        if let Some((name, _)) = self.joints.iter().find(|(k, _)| !names.contains(k)) {
            return Err(file_error(
                file,
                format!(
                    "joint {name:?} is not a joint of the chain (its joints: {})",
                    names.join(", ")
                ),
            ));
        }
        Ok(names
            .iter()
            .map(|n| {
                self.joints
                    .iter()
                    .find(|(k, _)| k == n)
                    .map_or(self.defaults, |(_, o)| o.or(&self.defaults))
            })
            .collect())
    }
}

// ---- layout ----------------------------------------------------------------------------------

#[derive(Deserialize)]
#[serde(deny_unknown_fields)]
struct RawPose {
    #[serde(default)]
    position: Option<[f64; 3]>,
    #[serde(default, deserialize_with = "some_f64")]
    theta: Option<f64>,
    #[serde(default, deserialize_with = "some_f64")]
    d: Option<f64>,
    #[serde(default, deserialize_with = "some_f64")]
    r: Option<f64>,
    #[serde(default, deserialize_with = "some_f64")]
    alpha: Option<f64>,
}

/// One sensor pose of a layout file, in its link's frame i: `{"position": [x, y, z],
/// "theta": θ_S}` (θ_S defaults to 0) or the eq. 7 parameters `{"d", "theta", "r", "alpha"}`.
#[derive(Debug, Clone, Copy, PartialEq, Deserialize)]
#[serde(try_from = "RawPose")]
pub struct PoseEntry(pub SensorPose);

impl TryFrom<RawPose> for PoseEntry {
    type Error = String;
    fn try_from(p: RawPose) -> Result<Self, String> {
        let finite = |field: &str, v: f64| {
            if v.is_finite() {
                Ok(v)
            } else {
                Err(format!(
                    "field `{field}` is {v}, it must be a finite number"
                ))
            }
        };
        let pose = match (p.position, p.d, p.r, p.alpha) {
            (Some(x), None, None, None) => {
                for v in x {
                    finite("position", v)?;
                }
                SensorPose::from_position(x, finite("theta", p.theta.unwrap_or(0.0))?)
            }
            (None, Some(d), Some(r), Some(alpha)) => {
                let Some(theta) = p.theta else {
                    return Err("field `theta` is missing: a pose in eq. 7 parameters gives all of `d`, `theta`, `r`, `alpha`".into());
                };
                SensorPose {
                    d: finite("d", d)?,
                    theta: finite("theta", theta)?,
                    r: finite("r", r)?,
                    alpha: finite("alpha", alpha)?,
                }
            }
            (Some(_), ..) => {
                return Err(
                    "gives both `position` and eq. 7 parameters (`d`, `r`, `alpha`): give one form"
                        .into(),
                );
            }
            (None, ..) => {
                return Err("a pose is either {\"position\": [x, y, z], \"theta\": θ} or {\"d\", \"theta\", \"r\", \"alpha\"} (all four)".into());
            }
        };
        Ok(Self(pose))
    }
}

impl Named for PoseEntry {
    const WHAT: &'static str = "link";
}

/// One entry of the layout's `mounted` list: a link name, or a 1-based link index written as
/// a number or a string (kept as its text, resolved against the chain by [`link_index`]).
struct LinkKey(String);

impl<'de> Deserialize<'de> for LinkKey {
    fn deserialize<D: Deserializer<'de>>(d: D) -> Result<Self, D::Error> {
        struct V;
        impl Visitor<'_> for V {
            type Value = LinkKey;
            fn expecting(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
                f.write_str("a link name or a 1-based link index")
            }
            fn visit_str<E: de::Error>(self, v: &str) -> Result<LinkKey, E> {
                Ok(LinkKey(v.to_owned()))
            }
            fn visit_u64<E: de::Error>(self, v: u64) -> Result<LinkKey, E> {
                Ok(LinkKey(v.to_string()))
            }
            fn visit_i64<E: de::Error>(self, v: i64) -> Result<LinkKey, E> {
                Ok(LinkKey(v.to_string()))
            }
        }
        d.deserialize_any(V)
    }
}

/// The `mounted` list: link keys in the file's order, refused when empty.
struct Mounted(Vec<String>);

impl<'de> Deserialize<'de> for Mounted {
    fn deserialize<D: Deserializer<'de>>(d: D) -> Result<Self, D::Error> {
        let keys = Vec::<LinkKey>::deserialize(d)
            .map_err(|e| de::Error::custom(format!("mounted: {e}")))?;
        if keys.is_empty() {
            return Err(de::Error::custom(
                "mounted: the list is empty (it names the links that carry a sensor; leave the key out for a sensor on every link)",
            ));
        }
        Ok(Self(keys.into_iter().map(|k| k.0).collect()))
    }
}

#[derive(Deserialize)]
#[serde(deny_unknown_fields)]
struct RawLayout {
    format: String,
    #[serde(default)]
    sensors: Entries<PoseEntry>,
    #[serde(default, rename = "true")]
    true_sensors: Option<Entries<PoseEntry>>,
    #[serde(default)]
    mounted: Option<Mounted>,
}

/// A parsed layout file ([`LAYOUT_FORMAT`]): poses keyed by link name or 1-based link index,
/// in the file's order.
#[derive(Debug, Clone, PartialEq, Default)]
pub struct LayoutFile {
    /// The nominal mounting (`sensors`).
    pub sensors: Vec<(String, SensorPose)>,
    /// The true mounting (`true`), if given.
    pub true_sensors: Option<Vec<(String, SensorPose)>>,
    /// The links that carry a sensor (`mounted`: link names or 1-based indices, as the
    /// `sensors` keys, in the file's order; never empty); `None`: every link.
    pub mounted: Option<Vec<String>>,
}

impl LayoutFile {
    /// Parses a layout file (`file` names it in errors and chooses the syntax).
    ///
    /// # Errors
    /// Malformed JSON/TOML, a wrong `format`, an unknown key, a pose that is neither form, a
    /// non-finite number, a link given twice.
    pub fn parse(text: &str, file: &str) -> Result<Self, RobotError> {
        let raw: RawLayout = parse(text, file)?;
        if raw.format != LAYOUT_FORMAT {
            return Err(file_error(
                file,
                format!(
                    "format {:?} is not {LAYOUT_FORMAT:?} (a layout file)",
                    raw.format
                ),
            ));
        }
        let poses = |e: Entries<PoseEntry>| e.0.into_iter().map(|(k, p)| (k, p.0)).collect();
        Ok(Self {
            sensors: poses(raw.sensors),
            true_sensors: raw.true_sensors.map(poses),
            mounted: raw.mounted.map(|m| m.0),
        })
    }

    /// Which of the links `link_names` (link 1..n) carry a sensor: the `mounted` list's, every
    /// link without it.
    ///
    /// # Errors
    /// An entry that is neither a link's name nor an index 1..=n; two entries naming one link.
    pub fn resolve_mounted(
        &self,
        link_names: &[String],
        file: &str,
    ) -> Result<Vec<bool>, RobotError> {
        match &self.mounted {
            None => Ok(vec![true; link_names.len()]),
            Some(keys) => {
                links_of(keys, link_names).map_err(|m| file_error(file, format!("mounted: {m}")))
            }
        }
    }

    /// The nominal and true layouts of the links `link_names` (link 1..n): the file's poses,
    /// `default` for the links the file leaves out, and for the true mounting the `true`
    /// section's poses, [`crate::model::true_layout`] of the nominal one for the links it
    /// leaves out (all of them without a `true` section).
    ///
    /// # Errors
    /// A key that is neither a link's name nor an index 1..=n; two keys naming one link.
    pub fn resolve(
        &self,
        link_names: &[String],
        default: &[SensorPose],
        file: &str,
    ) -> Result<(Vec<SensorPose>, Vec<SensorPose>), RobotError> {
        let place = |section: &str,
                     entries: &[(String, SensorPose)],
                     out: &mut Vec<SensorPose>|
         -> Result<(), RobotError> {
            let mut by: Vec<Option<&str>> = vec![None; link_names.len()];
            for (key, pose) in entries {
                let i = link_index(key, link_names)
                    .map_err(|m| file_error(file, format!("{section}: link {key:?}: {m}")))?;
                if let Some(prev) = by[i] {
                    return Err(file_error(
                        file,
                        format!(
                            "{section}: links {prev:?} and {key:?} both name link {} ({})",
                            i + 1,
                            link_names[i]
                        ),
                    ));
                }
                by[i] = Some(key);
                out[i] = *pose;
            }
            Ok(())
        };
        let mut nominal = default.to_vec();
        place("sensors", &self.sensors, &mut nominal)?;
        let mut truth = crate::model::true_layout(&nominal);
        if let Some(t) = &self.true_sensors {
            place("true", t, &mut truth)?;
        }
        Ok((nominal, truth))
    }
}

/// The set of links `keys` names (link names or 1-based indices, [`link_index`]), as one flag
/// per link of `link_names`: the layout's `mounted` list, `harness placement --links`.
///
/// # Errors
/// No key; a key naming no link (the message lists the chain's links); two keys naming one
/// link. Each message names the key.
pub fn links_of(keys: &[String], link_names: &[String]) -> Result<Vec<bool>, String> {
    if keys.is_empty() {
        return Err("no link is named".into());
    }
    let mut by: Vec<Option<&str>> = vec![None; link_names.len()];
    for key in keys {
        let i = link_index(key, link_names).map_err(|m| format!("link {key:?}: {m}"))?;
        if let Some(prev) = by[i] {
            return Err(if prev == key {
                format!("link {key:?} is given twice")
            } else {
                format!(
                    "links {prev:?} and {key:?} both name link {} ({})",
                    i + 1,
                    link_names[i]
                )
            });
        }
        by[i] = Some(key);
    }
    Ok(by.iter().map(Option::is_some).collect())
}

/// The 0-based index of the link `key` names: a link's name first, else a 1-based index.
pub fn link_index(key: &str, link_names: &[String]) -> Result<usize, String> {
    if let Some(i) = link_names.iter().position(|l| l == key) {
        return Ok(i);
    }
    match key.parse::<usize>() {
        Ok(i) if (1..=link_names.len()).contains(&i) => Ok(i - 1),
        _ => Err(format!(
            "is neither a link of the chain ({}) nor an index 1 to {}",
            link_names.join(", "),
            link_names.len()
        )),
    }
}
