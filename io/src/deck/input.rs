//! The deck as written (before library materials are expanded and defaults filled in), and
//! the reading of tagged tables (`type = "..."`, `shape = "..."`) that keeps the key path.
//!
//! Serde's derived internally tagged enums buffer the table before choosing the variant, and
//! the buffered replay is invisible to `serde_path_to_error`: an error in `rho0` would only
//! be known to be "somewhere in `materials[0].eos`". The models below are therefore read by a
//! visitor that takes the tag key first (the document's tables are reordered so that it is
//! first), then hands the rest of the same map to the variant's parameter struct, so every
//! error inside keeps its full path. A tag this module does not list is read through the
//! enum's own derived implementation, which is exact about the variant names it accepts but
//! locates errors only to the table.
//!
//! Arrays of quantities (`lo = [0, "3 cm"]`, `velocity = [0, "-5 km/s"]`) are read element by
//! element, so an error in one element is located to that element.

use didymos_amr::CoordSys;
use didymos_physics::eos::{
    EosSpec, IdealGasParams, MieGruneisenParams, StiffenedGasParams, TillotsonParams,
};
use didymos_physics::hydro::Closure;
use didymos_physics::shapes::Shape;
use didymos_physics::strength::{StrengthSpec, VonMisesParams, YieldAveraging};
use didymos_physics::units::{self, Kind};
use serde::de::{
    self, DeserializeOwned, DeserializeSeed, Deserializer, MapAccess, SeqAccess, Visitor,
};
use serde::Deserialize;
use std::fmt;
use std::marker::PhantomData;

/// Top level of a deck as written.
#[derive(Debug, Deserialize)]
#[serde(deny_unknown_fields)]
pub(crate) struct DeckInput {
    /// Checked before deserialisation; kept here so the key is known to the schema.
    #[allow(dead_code)]
    pub(crate) version: i64,
    #[serde(default)]
    pub(crate) run: RunInput,
    #[serde(default)]
    pub(crate) mesh: Option<MeshInput>,
    #[serde(default)]
    pub(crate) boundaries: BoundariesInput,
    #[serde(default)]
    pub(crate) hydro: HydroInput,
    #[serde(default)]
    pub(crate) materials: Vec<MaterialInput>,
    #[serde(default)]
    pub(crate) regions: Vec<RegionInput>,
    #[serde(default)]
    pub(crate) output: OutputInput,
    #[serde(default)]
    pub(crate) amr: AmrInput,
    #[serde(default)]
    pub(crate) diagnostics: Option<DiagnosticsInput>,
}

/// `[diagnostics]` as written.
#[derive(Debug, Deserialize)]
#[serde(deny_unknown_fields)]
pub(crate) struct DiagnosticsInput {
    #[serde(deserialize_with = "units::length::deserialize")]
    pub(crate) surface: f64,
    pub(crate) target: Vec<String>,
    #[serde(default, deserialize_with = "units::opt::dimensionless::deserialize")]
    pub(crate) threshold: Option<f64>,
    #[serde(default, deserialize_with = "units::opt::length::deserialize")]
    pub(crate) ejecta_plane: Option<f64>,
    #[serde(default)]
    pub(crate) stations: Option<Vec<PointInput>>,
}

/// A point: one length per mesh axis.
#[derive(Debug, Deserialize)]
#[serde(transparent)]
pub(crate) struct PointInput(#[serde(deserialize_with = "lengths")] pub(crate) Vec<f64>);

/// `[amr]` as written.
#[derive(Debug, Default, Deserialize)]
#[serde(deny_unknown_fields)]
pub(crate) struct AmrInput {
    #[serde(default)]
    pub(crate) max_level: Option<i64>,
    #[serde(default)]
    pub(crate) regrid_interval: Option<i64>,
    #[serde(default)]
    pub(crate) buffer: Option<i64>,
    #[serde(default)]
    pub(crate) refine_materials: Option<Vec<String>>,
    #[serde(default)]
    pub(crate) interfaces: Option<bool>,
    #[serde(default, deserialize_with = "units::opt::dimensionless::deserialize")]
    pub(crate) lohner_refine: Option<f64>,
    #[serde(default, deserialize_with = "units::opt::dimensionless::deserialize")]
    pub(crate) lohner_derefine: Option<f64>,
    #[serde(default)]
    pub(crate) fields: Option<Vec<String>>,
    #[serde(default)]
    pub(crate) mixed_cells: Option<bool>,
    #[serde(default, deserialize_with = "units::opt::dimensionless::deserialize")]
    pub(crate) gradient_refine: Option<f64>,
    #[serde(default, deserialize_with = "units::opt::dimensionless::deserialize")]
    pub(crate) gradient_derefine: Option<f64>,
    #[serde(default)]
    pub(crate) shock_level: Option<i64>,
    #[serde(default)]
    pub(crate) regions: Vec<AmrRegionInput>,
}

/// One `[[amr.regions]]` entry as written.
#[derive(Debug, Deserialize)]
#[serde(deny_unknown_fields)]
pub(crate) struct AmrRegionInput {
    pub(crate) kind: String,
    pub(crate) level: i64,
    #[serde(default, deserialize_with = "opt_lengths")]
    pub(crate) lo: Option<Vec<f64>>,
    #[serde(default, deserialize_with = "opt_lengths")]
    pub(crate) hi: Option<Vec<f64>>,
    #[serde(default, deserialize_with = "opt_lengths")]
    pub(crate) center: Option<Vec<f64>>,
    #[serde(default, deserialize_with = "units::opt::length::deserialize")]
    pub(crate) radius: Option<f64>,
}

/// `[run]` as written.
#[derive(Debug, Default, Deserialize)]
#[serde(deny_unknown_fields)]
pub(crate) struct RunInput {
    #[serde(default)]
    pub(crate) name: Option<String>,
    #[serde(default, deserialize_with = "units::opt::time::deserialize")]
    pub(crate) end_time: Option<f64>,
}

/// One `[[materials]]` entry as written.
#[derive(Debug, Deserialize)]
#[serde(deny_unknown_fields)]
pub(crate) struct MaterialInput {
    pub(crate) name: String,
    #[serde(default)]
    pub(crate) library: Option<String>,
    #[serde(default)]
    pub(crate) source: Option<String>,
    #[serde(default, deserialize_with = "eos")]
    pub(crate) eos: Option<EosSpec>,
    #[serde(default, deserialize_with = "strength")]
    pub(crate) strength: Option<StrengthSpec>,
    #[serde(default)]
    pub(crate) background: bool,
    #[serde(default, deserialize_with = "units::opt::dimensionless::deserialize")]
    pub(crate) shock_slope: Option<f64>,
}

/// `[mesh]` as written.
#[derive(Debug, Deserialize)]
#[serde(deny_unknown_fields)]
pub(crate) struct MeshInput {
    #[serde(default)]
    pub(crate) geometry: CoordSys,
    #[serde(deserialize_with = "lengths")]
    pub(crate) lo: Vec<f64>,
    #[serde(deserialize_with = "lengths")]
    pub(crate) hi: Vec<f64>,
    pub(crate) cells: Vec<i64>,
    #[serde(default)]
    pub(crate) block: Option<Vec<i64>>,
}

/// `[boundaries]` as written: a side the deck does not give is `None`.
#[derive(Debug, Default, Deserialize)]
#[serde(deny_unknown_fields)]
pub(crate) struct BoundariesInput {
    #[serde(default, deserialize_with = "side")]
    pub(crate) x_lo: Option<SideInput>,
    #[serde(default, deserialize_with = "side")]
    pub(crate) x_hi: Option<SideInput>,
    #[serde(default, deserialize_with = "side")]
    pub(crate) y_lo: Option<SideInput>,
    #[serde(default, deserialize_with = "side")]
    pub(crate) y_hi: Option<SideInput>,
    #[serde(default, deserialize_with = "side")]
    pub(crate) z_lo: Option<SideInput>,
    #[serde(default, deserialize_with = "side")]
    pub(crate) z_hi: Option<SideInput>,
}

impl BoundariesInput {
    /// The sides in the order x_lo, x_hi, y_lo, y_hi, z_lo, z_hi.
    pub(crate) fn into_sides(self) -> [Option<SideInput>; 6] {
        [
            self.x_lo, self.x_hi, self.y_lo, self.y_hi, self.z_lo, self.z_hi,
        ]
    }
}

/// One boundary side as written: a plain kind, or an inflow table.
#[derive(Debug)]
pub(crate) enum SideInput {
    Reflecting,
    Outflow,
    Periodic,
    Absorbing,
    Inflow(InflowInput),
}

/// An inflow table as written (`type = "inflow"` already taken).
#[derive(Debug, Deserialize)]
#[serde(deny_unknown_fields)]
pub(crate) struct InflowInput {
    pub(crate) material: String,
    #[serde(default, deserialize_with = "units::opt::density::deserialize")]
    pub(crate) density: Option<f64>,
    #[serde(default, deserialize_with = "opt_velocities")]
    pub(crate) velocity: Option<Vec<f64>>,
    #[serde(default, deserialize_with = "units::opt::specific_energy::deserialize")]
    pub(crate) energy: Option<f64>,
    #[serde(default, deserialize_with = "units::opt::temperature::deserialize")]
    pub(crate) temperature: Option<f64>,
    #[serde(default, deserialize_with = "units::opt::pressure::deserialize")]
    pub(crate) pressure: Option<f64>,
}

/// `[hydro]` as written.
#[derive(Debug, Default, Deserialize)]
#[serde(deny_unknown_fields)]
pub(crate) struct HydroInput {
    #[serde(default)]
    pub(crate) closure: Option<Closure>,
    #[serde(default)]
    pub(crate) mixed_cell_yield: Option<YieldAveraging>,
    #[serde(default, deserialize_with = "units::opt::dimensionless::deserialize")]
    pub(crate) cfl: Option<f64>,
    #[serde(default, deserialize_with = "units::opt::dimensionless::deserialize")]
    pub(crate) max_volume_change: Option<f64>,
    #[serde(default, deserialize_with = "units::opt::dimensionless::deserialize")]
    pub(crate) dt_growth: Option<f64>,
    #[serde(default, deserialize_with = "units::opt::dimensionless::deserialize")]
    pub(crate) dt_start_fraction: Option<f64>,
    #[serde(default, deserialize_with = "units::opt::dimensionless::deserialize")]
    pub(crate) passive_fraction: Option<f64>,
    #[serde(default, deserialize_with = "units::opt::velocity::deserialize")]
    pub(crate) fill_speed_cap: Option<f64>,
}

/// One `[[regions]]` entry as written.
#[derive(Debug, Deserialize)]
#[serde(deny_unknown_fields)]
pub(crate) struct RegionInput {
    pub(crate) material: String,
    #[serde(default, deserialize_with = "shape")]
    pub(crate) geometry: Option<Shape>,
    #[serde(default, deserialize_with = "units::opt::density::deserialize")]
    pub(crate) density: Option<f64>,
    #[serde(default, deserialize_with = "opt_velocities")]
    pub(crate) velocity: Option<Vec<f64>>,
    #[serde(default, deserialize_with = "units::opt::velocity::deserialize")]
    pub(crate) radial_velocity: Option<f64>,
    #[serde(default, deserialize_with = "opt_lengths")]
    pub(crate) radial_origin: Option<Vec<f64>>,
    #[serde(default, deserialize_with = "units::opt::specific_energy::deserialize")]
    pub(crate) energy: Option<f64>,
    #[serde(default, deserialize_with = "units::opt::temperature::deserialize")]
    pub(crate) temperature: Option<f64>,
    #[serde(default, deserialize_with = "units::opt::pressure::deserialize")]
    pub(crate) pressure: Option<f64>,
    #[serde(default)]
    pub(crate) deposit_energy: Option<RawQuantity>,
    #[serde(default)]
    pub(crate) samples: Option<i64>,
}

/// `[output]` as written.
#[derive(Debug, Default, Deserialize)]
#[serde(deny_unknown_fields)]
pub(crate) struct OutputInput {
    #[serde(default)]
    pub(crate) directory: Option<String>,
    #[serde(default, deserialize_with = "units::opt::time::deserialize")]
    pub(crate) history_interval: Option<f64>,
    #[serde(default, deserialize_with = "units::opt::time::deserialize")]
    pub(crate) plot_interval: Option<f64>,
    #[serde(default, deserialize_with = "units::opt::time::deserialize")]
    pub(crate) checkpoint_interval: Option<f64>,
    #[serde(default)]
    pub(crate) history_cycles: Option<i64>,
    #[serde(default)]
    pub(crate) plot_cycles: Option<i64>,
    #[serde(default)]
    pub(crate) checkpoint_cycles: Option<i64>,
}

/// A quantity whose dimension is known only once the mesh is (`deposit_energy`: J per radian
/// in r–z, J/m in planar 2-D, J/m² in 1-D): a plain SI number, or the string as written.
#[derive(Debug, Clone, PartialEq)]
pub(crate) enum RawQuantity {
    Number(f64),
    Text(String),
}

impl<'de> Deserialize<'de> for RawQuantity {
    fn deserialize<D: Deserializer<'de>>(d: D) -> Result<Self, D::Error> {
        struct RawVisitor;
        impl Visitor<'_> for RawVisitor {
            type Value = RawQuantity;
            fn expecting(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
                f.write_str(
                    "an energy (a number in J, or a string with a unit, e.g. \"1 MJ\"; \
                     per radian in r–z, per metre in planar 2-D, per square metre in 1-D)",
                )
            }
            fn visit_i64<E: de::Error>(self, v: i64) -> Result<RawQuantity, E> {
                Ok(RawQuantity::Number(v as f64))
            }
            fn visit_u64<E: de::Error>(self, v: u64) -> Result<RawQuantity, E> {
                Ok(RawQuantity::Number(v as f64))
            }
            fn visit_f64<E: de::Error>(self, v: f64) -> Result<RawQuantity, E> {
                if v.is_finite() {
                    Ok(RawQuantity::Number(v))
                } else {
                    Err(E::custom("expected a finite energy"))
                }
            }
            fn visit_str<E: de::Error>(self, v: &str) -> Result<RawQuantity, E> {
                Ok(RawQuantity::Text(v.to_string()))
            }
        }
        d.deserialize_any(RawVisitor)
    }
}

/// One quantity of a fixed kind: an element of a quantity array.
struct Quantity(Kind);

impl<'de> DeserializeSeed<'de> for Quantity {
    type Value = f64;
    fn deserialize<D: Deserializer<'de>>(self, d: D) -> Result<f64, D::Error> {
        units::deserialize_kind(d, self.0)
    }
}

/// An array of quantities of one kind, read element by element so that each element's errors
/// carry its index.
struct Quantities(Kind);

impl<'de> Visitor<'de> for Quantities {
    type Value = Vec<f64>;
    fn expecting(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        write!(
            f,
            "an array, each element a {} (a number in {} or a string with a unit, e.g. {})",
            self.0.name(),
            self.0.si_unit(),
            self.0.example()
        )
    }
    fn visit_seq<A: SeqAccess<'de>>(self, mut seq: A) -> Result<Vec<f64>, A::Error> {
        let mut out = Vec::with_capacity(seq.size_hint().unwrap_or(3).min(3));
        while let Some(v) = seq.next_element_seed(Quantity(self.0))? {
            out.push(v);
        }
        Ok(out)
    }
}

fn lengths<'de, D: Deserializer<'de>>(d: D) -> Result<Vec<f64>, D::Error> {
    d.deserialize_seq(Quantities(Kind::Length))
}

fn opt_lengths<'de, D: Deserializer<'de>>(d: D) -> Result<Option<Vec<f64>>, D::Error> {
    lengths(d).map(Some)
}

fn opt_velocities<'de, D: Deserializer<'de>>(d: D) -> Result<Option<Vec<f64>>, D::Error> {
    d.deserialize_seq(Quantities(Kind::Velocity)).map(Some)
}

/// A shape's point or direction: 1 to 3 components, missing ones 0 (as
/// [`didymos_physics::shapes`] defines them).
fn components<'de, D: Deserializer<'de>>(d: D, kind: Kind) -> Result<[f64; 3], D::Error> {
    let v = d.deserialize_seq(Quantities(kind))?;
    if v.is_empty() || v.len() > 3 {
        return Err(de::Error::custom(
            "expected 1 to 3 components (x, y, z; missing ones are 0)",
        ));
    }
    let mut out = [0.0; 3];
    out[..v.len()].copy_from_slice(&v);
    Ok(out)
}

fn point<'de, D: Deserializer<'de>>(d: D) -> Result<[f64; 3], D::Error> {
    components(d, Kind::Length)
}

fn direction<'de, D: Deserializer<'de>>(d: D) -> Result<[f64; 3], D::Error> {
    components(d, Kind::Dimensionless)
}

/// `shape = "half_space"`.
#[derive(Deserialize)]
#[serde(deny_unknown_fields)]
struct HalfSpaceInput {
    #[serde(deserialize_with = "point")]
    point: [f64; 3],
    #[serde(deserialize_with = "direction")]
    normal: [f64; 3],
}

/// `shape = "sphere"`.
#[derive(Deserialize)]
#[serde(deny_unknown_fields)]
struct SphereInput {
    #[serde(alias = "center", deserialize_with = "point")]
    centre: [f64; 3],
    #[serde(deserialize_with = "units::length::deserialize")]
    radius: f64,
}

/// `shape = "box"`.
#[derive(Deserialize)]
#[serde(deny_unknown_fields)]
struct BoxInput {
    #[serde(deserialize_with = "point")]
    lo: [f64; 3],
    #[serde(deserialize_with = "point")]
    hi: [f64; 3],
}

/// `shape = "cylinder"`.
#[derive(Deserialize)]
#[serde(deny_unknown_fields)]
struct CylinderInput {
    #[serde(alias = "center", deserialize_with = "point")]
    centre: [f64; 3],
    #[serde(deserialize_with = "direction")]
    axis: [f64; 3],
    #[serde(deserialize_with = "units::length::deserialize")]
    radius: f64,
    #[serde(deserialize_with = "units::length::deserialize")]
    half_length: f64,
}

fn shape<'de, D: Deserializer<'de>>(d: D) -> Result<Option<Shape>, D::Error> {
    d.deserialize_map(TaggedVisitor::<Shape>(PhantomData))
        .map(Some)
}

impl Tagged for Shape {
    const TAG: &'static str = "shape";
    const WHAT: &'static str =
        "a shape table with a `shape` key (\"half_space\", \"sphere\", \"box\" or \"cylinder\")";
    fn from_map<'de, A: MapAccess<'de>>(tag: &str, map: A) -> Result<Self, A::Error> {
        match tag {
            "half_space" => params::<HalfSpaceInput, A>(map).map(|s| Shape::HalfSpace {
                point: s.point,
                normal: s.normal,
            }),
            "sphere" => params::<SphereInput, A>(map).map(|s| Shape::Sphere {
                centre: s.centre,
                radius: s.radius,
            }),
            "box" => params::<BoxInput, A>(map).map(|s| Shape::Box { lo: s.lo, hi: s.hi }),
            "cylinder" => params::<CylinderInput, A>(map).map(|s| Shape::Cylinder {
                centre: s.centre,
                axis: s.axis,
                radius: s.radius,
                half_length: s.half_length,
            }),
            _ => derived(tag, map),
        }
    }
}

/// The plain boundary kinds; `inflow` takes a table.
const SIDE_KINDS: &str = "`reflecting`, `outflow`, `periodic`, `absorbing`, or an inflow \
                          table with `type = \"inflow\"`";

fn side<'de, D: Deserializer<'de>>(d: D) -> Result<Option<SideInput>, D::Error> {
    d.deserialize_any(SideVisitor).map(Some)
}

/// A boundary side: `"outflow"`, or a table tagged by `type` (`{ type = "inflow", ... }`; the
/// plain kinds may be written as tables too).
struct SideVisitor;

impl SideVisitor {
    fn plain<E: de::Error>(kind: &str) -> Result<SideInput, E> {
        match kind {
            "reflecting" => Ok(SideInput::Reflecting),
            "outflow" => Ok(SideInput::Outflow),
            "periodic" => Ok(SideInput::Periodic),
            "absorbing" => Ok(SideInput::Absorbing),
            other => Err(E::custom(format!(
                "unknown variant `{other}`, expected one of {SIDE_KINDS}"
            ))),
        }
    }
}

impl<'de> Visitor<'de> for SideVisitor {
    type Value = SideInput;

    fn expecting(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        write!(f, "a boundary kind: {SIDE_KINDS}")
    }

    fn visit_str<E: de::Error>(self, v: &str) -> Result<SideInput, E> {
        if v == "inflow" {
            return Err(E::custom(
                "expected an inflow table, e.g. `{ type = \"inflow\", material = \"gas\", \
                 velocity = [0, \"-1 km/s\"] }`: an inflow needs at least its material",
            ));
        }
        Self::plain(v)
    }

    fn visit_map<A: MapAccess<'de>>(self, mut map: A) -> Result<SideInput, A::Error> {
        match map.next_key::<String>()? {
            Some(k) if k == "type" => {}
            _ => return Err(de::Error::missing_field("type")),
        }
        let tag: String = map.next_value()?;
        match tag.as_str() {
            "inflow" => params::<InflowInput, A>(map).map(SideInput::Inflow),
            other => {
                let kind = Self::plain(other)?;
                params::<NoParams, A>(map).map(|_| kind)
            }
        }
    }
}

fn eos<'de, D: Deserializer<'de>>(d: D) -> Result<Option<EosSpec>, D::Error> {
    d.deserialize_map(TaggedVisitor::<EosSpec>(PhantomData))
        .map(Some)
}

fn strength<'de, D: Deserializer<'de>>(d: D) -> Result<Option<StrengthSpec>, D::Error> {
    d.deserialize_map(TaggedVisitor::<StrengthSpec>(PhantomData))
        .map(Some)
}

/// A model enum whose deck form is a table tagged by a key (`type`, or `shape` for shapes).
pub(crate) trait Tagged: DeserializeOwned {
    /// The key that names the variant.
    const TAG: &'static str = "type";
    /// What the table is, for messages ("an equation-of-state table").
    const WHAT: &'static str;
    /// Reads the parameters of the variant named `tag` from the rest of `map`.
    fn from_map<'de, A: MapAccess<'de>>(tag: &str, map: A) -> Result<Self, A::Error>;
}

impl Tagged for EosSpec {
    const WHAT: &'static str = "an equation-of-state table with a `type` key";
    fn from_map<'de, A: MapAccess<'de>>(tag: &str, map: A) -> Result<Self, A::Error> {
        match tag {
            "ideal_gas" => params::<IdealGasParams, A>(map).map(EosSpec::IdealGas),
            "stiffened_gas" => params::<StiffenedGasParams, A>(map).map(EosSpec::StiffenedGas),
            "mie_gruneisen" => params::<MieGruneisenParams, A>(map).map(EosSpec::MieGruneisen),
            "tillotson" => params::<TillotsonParams, A>(map).map(EosSpec::Tillotson),
            _ => derived(tag, map),
        }
    }
}

/// `type = "none"` takes no other keys.
#[derive(Deserialize)]
#[serde(deny_unknown_fields)]
struct NoParams {}

impl Tagged for StrengthSpec {
    const WHAT: &'static str = "a strength table with a `type` key";
    fn from_map<'de, A: MapAccess<'de>>(tag: &str, map: A) -> Result<Self, A::Error> {
        match tag {
            "none" => params::<NoParams, A>(map).map(|_| StrengthSpec::None),
            "von_mises" => params::<VonMisesParams, A>(map).map(StrengthSpec::VonMises),
            _ => derived(tag, map),
        }
    }
}

/// Reads a parameter struct from the rest of a tagged table, through the same (path-tracked)
/// map.
fn params<'de, P: Deserialize<'de>, A: MapAccess<'de>>(map: A) -> Result<P, A::Error> {
    P::deserialize(de::value::MapAccessDeserializer::new(map))
}

/// Any other tag: rebuild the table and let the enum's derived implementation read it (it
/// names the accepted variants when the tag is unknown).
fn derived<'de, T: Tagged, A: MapAccess<'de>>(tag: &str, mut map: A) -> Result<T, A::Error> {
    let mut table = toml::Table::new();
    table.insert(T::TAG.to_string(), toml::Value::String(tag.to_string()));
    while let Some(k) = map.next_key::<String>()? {
        let v: toml::Value = map.next_value()?;
        table.insert(k, v);
    }
    T::deserialize(toml::Value::Table(table)).map_err(|e| de::Error::custom(e.message()))
}

struct TaggedVisitor<T>(PhantomData<T>);

impl<'de, T: Tagged> Visitor<'de> for TaggedVisitor<T> {
    type Value = T;

    fn expecting(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        f.write_str(T::WHAT)
    }

    fn visit_map<A: MapAccess<'de>>(self, mut map: A) -> Result<T, A::Error> {
        // The document's tables have the tag key moved first, so any other first key means
        // there is no tag at all.
        match map.next_key::<String>()? {
            Some(k) if k == T::TAG => {}
            _ => return Err(de::Error::missing_field(T::TAG)),
        }
        let tag: String = map.next_value()?;
        T::from_map(&tag, map)
    }
}
