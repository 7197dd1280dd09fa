//! Decks: TOML input files with unit strings, `--set` overrides, and the resolved deck.
//!
//! A deck is TOML with a `version` key (currently 1). Every table rejects keys it does not
//! know; model tables are tagged by `type` (region shapes by `shape`); quantities are plain
//! SI numbers or strings with units (`"0.635 cm"`, `"5 km/s"`, `"2.59e-2 eV"`), converted to
//! SI on reading by [`didymos_physics::units`]. The format is described for users in the book's
//! `user-guide/decks.md`.
//!
//! Reading happens in stages, each of which stops at the first problem and reports it as one
//! [`DeckError`] naming the file, line and column, the key path and what was expected:
//!
//! 1. the text is parsed by `toml_edit`, which keeps byte spans (syntax errors carry theirs);
//! 2. `--set` overrides are applied to a copy of the document;
//! 3. the `version` key is checked;
//! 4. the document is deserialised through `serde_path_to_error`, so every error knows its
//!    key path;
//! 5. library materials are expanded, names checked for uniqueness, and every model's
//!    `validate()` is run, its `ParamError::field` appended to the model's path;
//! 6. the run sections (`[mesh]`, `[boundaries]`, `[hydro]`, `[[regions]]`, `[output]`) get
//!    their defaults and are checked against each other: regions and inflows name materials
//!    of the deck, vectors have one component per mesh axis, r–z meshes keep their axis
//!    reflecting, periodic sides come in pairs.
//!
//! Every error thus ends up as a key path (array elements included: `mesh.cells[1]`), which is
//! then looked up in the original document for a span (the value of the key; the enclosing
//! table for a missing key; the key itself for an unknown key), or attributed to the `--set`
//! argument that wrote it.
//!
//! A new section is a field in `input::DeckInput` and in [`Deck`], plus a line in
//! `resolve` if it has defaults to fill in or cross-references to check; the error
//! machinery is path-based and needs no change.

mod classify;
mod input;
mod locate;
mod overrides;
mod path;
mod sections;

pub use sections::{
    AmrRegion, AmrSpec, BoundarySide, BoundarySpec, DiagnosticsSpec, HydroSpec, InflowSpec, Mesh,
    OutputSpec, Region, DEFAULT_BLOCK, DEFAULT_HISTORY_ROWS, MAX_MATERIALS, MAX_SAMPLES,
};

use didymos_physics::eos::{EosSpec, ParamError};
use didymos_physics::materials;
use didymos_physics::strength::StrengthSpec;
use input::DeckInput;
use locate::Anchor;
use overrides::Applied;
use path::KeyPath;
use serde::Serialize;
use std::collections::HashMap;
use std::fmt;
use std::path::Path;
use toml_edit::{ImDocument, Item, Value};

/// The deck format version this build reads.
pub const DECK_VERSION: i64 = 1;

/// A validated deck, all quantities SI, all defaults filled in, library materials expanded.
#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct Deck {
    /// Deck format version ([`DECK_VERSION`]).
    pub version: i64,
    /// `[run]`: name and duration.
    pub run: Run,
    /// `[mesh]`: the domain and its cells. Required by `didymos run`; optional for decks used
    /// only for their materials (`didymos hugoniot`, `didymos check`). When present, the run
    /// has an end time and at least one region.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub mesh: Option<Mesh>,
    /// `[boundaries]`: the condition on each side of the domain.
    pub boundaries: BoundarySpec,
    /// `[hydro]`: scheme and time-step settings.
    pub hydro: HydroSpec,
    /// `[[materials]]`, in deck order. Names are unique; at most [`MAX_MATERIALS`].
    pub materials: Vec<Material>,
    /// `[[regions]]`, in painting order (a later region on top). Empty exactly when there is
    /// no mesh.
    #[serde(skip_serializing_if = "Vec::is_empty")]
    pub regions: Vec<Region>,
    /// `[output]`: where and how often the run writes.
    pub output: OutputSpec,
    /// `[amr]`: adaptive refinement (none by default).
    pub amr: AmrSpec,
    /// `[diagnostics]`: crater, β and ejecta in the history (none by default).
    #[serde(skip_serializing_if = "Option::is_none")]
    pub diagnostics: Option<DiagnosticsSpec>,
}

/// The `[run]` section.
#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct Run {
    /// Run name; defaults to the deck's file stem.
    pub name: String,
    /// Simulated end time, s. `None` when the deck does not give one (the case decides).
    #[serde(skip_serializing_if = "Option::is_none")]
    pub end_time: Option<f64>,
}

/// One material: its name, where its parameters come from, and its models.
#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct Material {
    /// Unique name, used by later sections to refer to the material.
    pub name: String,
    /// Provenance of the parameters: the library entry's source for a library material, or
    /// the deck's own `source` string.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub source: Option<String>,
    /// Equation of state (SI parameters).
    pub eos: EosSpec,
    /// Strength parameters; [`StrengthSpec::None`] when the deck gives none.
    pub strength: StrengthSpec,
    /// Whether this is the background-gas fill: its sound speed does not limit the time step
    /// and its pressure floor is 0 Pa. Default false.
    pub background: bool,
    /// Shock slope dU_s/du_p for the Riemann solver (dimensionless, > 0); `None` when the deck
    /// does not give one, and the run derives it from the EOS.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub shock_slope: Option<f64>,
}

impl Deck {
    /// The material called `name`.
    pub fn material(&self, name: &str) -> Option<&Material> {
        self.materials.iter().find(|m| m.name == name)
    }

    /// The position of material `name` in [`Deck::materials`] (the solver's material index).
    pub fn material_index(&self, name: &str) -> Option<usize> {
        self.materials.iter().position(|m| m.name == name)
    }

    /// Number of mesh axes (1 or 2), `None` without a mesh.
    pub fn dimension(&self) -> Option<usize> {
        self.mesh.as_ref().map(Mesh::dimension)
    }

    /// The deck as it will be run: every quantity a plain SI number, every default written
    /// out, library materials expanded to their `eos` table and `source`. Parsing it back
    /// gives an equal [`Deck`]. `didymos check` prints this and runs store it as
    /// `deck.resolved.toml`.
    pub fn resolved_toml(&self) -> String {
        let header = "# didymos resolved deck: every quantity is a plain number in SI units \
                      (m, kg, s, K; Pa, J/kg, kg/m^3, m/s, J/kg/K); every default is written out.\n";
        match toml::to_string(self) {
            Ok(body) => format!("{header}{}", tidy(&body, self.dimension())),
            // Only non-finite numbers could fail here, and validation rejects them.
            Err(e) => format!("{header}# the deck could not be written out: {e}\n"),
        }
    }
}

/// Rewrites floats far from 1 in exponent form (`2.75e8`, `4.9999999999999996e-6`) instead of
/// the long positional form the serialiser writes. Both forms are the shortest digits that
/// read back to the same `f64`, so the rewrite is exact. Drops the boundary sides beyond the
/// mesh dimension, which a deck may not give (they are outflow and unused).
fn tidy(body: &str, dimension: Option<usize>) -> String {
    use toml_edit::visit_mut::{visit_value_mut, VisitMut};
    struct Floats;
    impl VisitMut for Floats {
        fn visit_value_mut(&mut self, node: &mut Value) {
            if let Value::Float(f) = node {
                let v = *f.value();
                let a = v.abs();
                if a != 0.0 && !(1e-3..1e6).contains(&a) {
                    if let Ok(mut new) = format!("{v:e}").parse::<Value>() {
                        *new.decor_mut() = f.decor().clone();
                        *node = new;
                    }
                }
            }
            visit_value_mut(self, node);
        }
    }
    match body.parse::<toml_edit::DocumentMut>() {
        Ok(mut doc) => {
            Floats.visit_document_mut(&mut doc);
            if let (Some(dim), Some(b)) = (
                dimension,
                doc.get_mut("boundaries").and_then(Item::as_table_like_mut),
            ) {
                for key in sections::SIDE_KEYS.iter().skip(2 * dim) {
                    b.remove(key);
                }
            }
            doc.to_string()
        }
        Err(_) => body.to_string(),
    }
}

/// What kind of problem a [`DeckError`] reports.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash)]
pub enum DeckErrorKind {
    /// The text is not valid TOML.
    Syntax,
    /// A key the schema does not have (in the deck or in a `--set` path).
    UnknownKey,
    /// A required key is absent.
    MissingKey,
    /// A value of the wrong TOML type (a string where a number belongs, ...).
    WrongType,
    /// A quantity whose unit has the wrong dimension (`"5 MPa"` for a velocity).
    WrongUnit,
    /// A unit symbol or expression that cannot be read.
    UnknownUnit,
    /// A value outside its physical range (negative density, ν ≥ 0.5, ...).
    Unphysical,
    /// A material name that is not in the library (or not defined in the deck).
    UnknownMaterial,
    /// A string that must be one of a fixed set is not (a model `type`, a convention).
    UnknownVariant,
    /// Keys that exclude each other, or a name used twice.
    Conflict,
    /// A `version` this build does not read.
    Version,
    /// Values that must agree do not: an array whose length is not the mesh dimension, a block
    /// size that does not divide the cell count, a periodic side without its partner.
    Mismatch,
    /// Valid input that this build cannot run yet (a 3-D mesh).
    Unsupported,
    /// A malformed `--set` argument, or one that does not fit the deck.
    Override,
    /// The deck file could not be read.
    Io,
}

/// One problem with a deck: where it is, which key, and what was expected.
///
/// Displayed as `deck.toml:12:9: materials[0].eos.rho0: <message>`, or with
/// `--set <arg>` in place of the line and column when the key was set by an override.
#[derive(Clone, Debug, PartialEq, Eq, thiserror::Error)]
pub struct DeckError {
    /// What kind of problem.
    pub kind: DeckErrorKind,
    /// The deck file, as given by the user.
    pub file: String,
    /// 1-based line, when known (`None` for `--set` and I/O errors).
    pub line: Option<u32>,
    /// 1-based column in characters, when known.
    pub column: Option<u32>,
    /// The `--set` argument the offending key came from, if it came from one.
    pub set_arg: Option<String>,
    /// Key path, e.g. `materials[0].eos.rho0`, when the problem belongs to a key.
    pub key: Option<String>,
    /// What is wrong and what was expected.
    pub message: String,
}

impl fmt::Display for DeckError {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        write!(f, "{}", self.file)?;
        if let Some(arg) = &self.set_arg {
            write!(f, ": --set {arg}")?;
        } else if let Some(line) = self.line {
            write!(f, ":{line}")?;
            if let Some(col) = self.column {
                write!(f, ":{col}")?;
            }
        }
        if let Some(key) = &self.key {
            write!(f, ": {key}")?;
        }
        write!(f, ": {}", self.message)
    }
}

/// Reads and validates the deck at `path`, applying `--set` overrides (`"path.to.key=value"`).
pub fn load_deck(path: &Path, overrides: &[String]) -> Result<Deck, DeckError> {
    let file = path.display().to_string();
    let text = std::fs::read_to_string(path).map_err(|e| DeckError {
        kind: DeckErrorKind::Io,
        file: file.clone(),
        line: None,
        column: None,
        set_arg: None,
        key: None,
        message: format!("cannot read the deck: {e}"),
    })?;
    parse_deck(&file, &text, overrides)
}

/// Parses and validates deck text. `file_name` is used in messages and, through its stem, as
/// the default run name.
pub fn parse_deck(file_name: &str, text: &str, overrides: &[String]) -> Result<Deck, DeckError> {
    let original = ImDocument::parse(text).map_err(|e| {
        let (line, column) = match e.span() {
            Some(s) => {
                let (l, c) = locate::line_col(text, s.start);
                (Some(l), Some(c))
            }
            None => (None, None),
        };
        DeckError {
            kind: DeckErrorKind::Syntax,
            file: file_name.to_string(),
            line,
            column,
            set_arg: None,
            key: None,
            message: format!(
                "TOML syntax error: {}",
                e.message().trim().replace('\n', "; ")
            ),
        }
    })?;

    let mut doc = original.clone().into_mut();
    let applied = overrides::apply(&mut doc, overrides).map_err(|e| DeckError {
        kind: DeckErrorKind::Override,
        file: file_name.to_string(),
        line: None,
        column: None,
        set_arg: Some(e.arg),
        key: e.path.map(|p| p.to_string()),
        message: e.message,
    })?;
    type_first(doc.as_item_mut());

    let ctx = Context {
        file: file_name,
        text,
        original: original.as_item(),
        current: doc.as_item(),
        applied: &applied,
    };
    check_version(&ctx)?;

    let de = toml_edit::de::Deserializer::from(doc.clone());
    let input: DeckInput = serde_path_to_error::deserialize(de).map_err(|e| {
        let path = KeyPath::from_serde(e.path());
        classify::serde_error(&ctx, path, e.inner().message())
    })?;
    resolve(&ctx, input)
}

/// Everything needed to turn a key path into a located [`DeckError`].
pub(crate) struct Context<'a> {
    file: &'a str,
    text: &'a str,
    /// The document as written, with spans.
    original: &'a Item,
    /// The document after overrides (what was deserialised).
    current: &'a Item,
    applied: &'a [Applied],
}

impl Context<'_> {
    /// An error at `path`, located in the file or attributed to the `--set` that wrote it.
    pub(crate) fn error(
        &self,
        kind: DeckErrorKind,
        path: &KeyPath,
        anchor: Anchor,
        message: String,
    ) -> DeckError {
        let mut err = DeckError {
            kind,
            file: self.file.to_string(),
            line: None,
            column: None,
            set_arg: self.override_for(path, anchor).map(str::to_string),
            key: (!path.0.is_empty()).then(|| path.to_string()),
            message,
        };
        if err.set_arg.is_none() {
            let (line, column) = match locate::span_for(self.original, path, anchor) {
                Some(s) => locate::line_col(self.text, s.start),
                // Nothing along the path has a span: the top-level table, which starts the file.
                None => (1, 1),
            };
            err.line = Some(line);
            err.column = Some(column);
        }
        err
    }

    /// The `--set` argument responsible for an error at `path`: the last override that set
    /// the key or one of its ancestors, or that created the node the error points at.
    fn override_for(&self, path: &KeyPath, anchor: Anchor) -> Option<&str> {
        let node = match anchor {
            Anchor::Parent => path.parent(),
            Anchor::Value | Anchor::Key => path.clone(),
        };
        let node_in_file = locate::node_at(self.original, &node).is_some();
        self.applied
            .iter()
            .rev()
            .find(|o| o.path.is_prefix_of(path) || (!node_in_file && node.is_prefix_of(&o.path)))
            .map(|o| o.arg.as_str())
    }

    /// The node at `path` in the deck as read (after overrides).
    pub(crate) fn current_node(&self, path: &KeyPath) -> Option<locate::Node<'_>> {
        locate::node_at(self.current, path)
    }

    /// An error about the value at `path`, with the value as written appended when it is a
    /// string (a quantity with a unit), so the SI figure in `message` can be matched to it.
    fn value_error(&self, kind: DeckErrorKind, path: &KeyPath, message: String) -> DeckError {
        let message = match self.current_node(path) {
            Some(node) if node.is_string() => match node.source_text() {
                Some(raw) => format!("{message} (from {raw})"),
                None => message,
            },
            _ => message,
        };
        self.error(kind, path, Anchor::Value, message)
    }

    /// An error from a model's `validate()`: `field` is relative to `base`. A field the deck
    /// does not give is reported as missing, one it gives as unphysical, with the value as
    /// written when it carries a unit.
    fn param_error(&self, base: &KeyPath, e: &ParamError) -> DeckError {
        let path = base.key(e.field);
        match self.current_node(&path) {
            Some(_) => self.value_error(DeckErrorKind::Unphysical, &path, e.message.clone()),
            None => self.error(
                DeckErrorKind::MissingKey,
                &path,
                Anchor::Parent,
                e.message.clone(),
            ),
        }
    }
}

/// Whether `key` names the variant of a tagged table (`type`, or `shape` in shape tables).
fn is_tag(key: &str) -> bool {
    key == "type" || key == "shape"
}

/// Moves every table's tag key (`type`, `shape`) first, so tagged tables can be read in one
/// pass without buffering (see [`input`]). Other keys keep their order.
fn type_first(item: &mut Item) {
    let order = |a: &str, b: &str| (!is_tag(a)).cmp(&!is_tag(b));
    match item {
        Item::Table(t) => {
            t.sort_values_by(|a, _, b, _| order(a.get(), b.get()));
            for (_, child) in t.iter_mut() {
                type_first(child);
            }
        }
        Item::ArrayOfTables(a) => {
            for t in a.iter_mut() {
                t.sort_values_by(|a, _, b, _| order(a.get(), b.get()));
                for (_, child) in t.iter_mut() {
                    type_first(child);
                }
            }
        }
        Item::Value(v) => type_first_value(v),
        Item::None => {}
    }
}

fn type_first_value(v: &mut Value) {
    match v {
        Value::InlineTable(t) => {
            t.sort_values_by(|a, _, b, _| (!is_tag(a.get())).cmp(&!is_tag(b.get())));
            for (_, child) in t.iter_mut() {
                type_first_value(child);
            }
        }
        Value::Array(a) => {
            for child in a.iter_mut() {
                type_first_value(child);
            }
        }
        _ => {}
    }
}

fn check_version(ctx: &Context<'_>) -> Result<(), DeckError> {
    let path = KeyPath::root().key("version");
    match ctx.current_node(&path) {
        None => Err(ctx.error(
            DeckErrorKind::MissingKey,
            &path,
            Anchor::Parent,
            format!("missing required key `version`: expected `version = {DECK_VERSION}` at the top of the deck"),
        )),
        Some(locate::Node::Value(Value::Integer(v))) if *v.value() == DECK_VERSION => Ok(()),
        Some(locate::Node::Value(Value::Integer(v))) => Err(ctx.error(
            DeckErrorKind::Version,
            &path,
            Anchor::Value,
            format!(
                "unsupported deck version {}: this build of didymos reads version {DECK_VERSION}",
                v.value()
            ),
        )),
        Some(node) => Err(ctx.error(
            DeckErrorKind::WrongType,
            &path,
            Anchor::Value,
            format!(
                "expected the integer deck version {DECK_VERSION}, got {}",
                node.source_text().unwrap_or_else(|| "a table".to_string())
            ),
        )),
    }
}

/// Expands library materials, fills in defaults, checks names and cross-references, and runs
/// every model's validation.
fn resolve(ctx: &Context<'_>, input: DeckInput) -> Result<Deck, DeckError> {
    let run_path = KeyPath::root().key("run");
    let run = Run {
        name: input.run.name.unwrap_or_else(|| default_run_name(ctx.file)),
        end_time: input.run.end_time,
    };
    if let Some(t) = run.end_time {
        if t <= 0.0 {
            return Err(ctx.param_error(
                &run_path,
                &ParamError::new(
                    "end_time",
                    format!("expected an end time > 0 (e.g. \"100 us\"), got {t} s"),
                ),
            ));
        }
    }

    if input.materials.len() > MAX_MATERIALS {
        return Err(ctx.error(
            DeckErrorKind::Unsupported,
            &KeyPath::root().key("materials").index(MAX_MATERIALS),
            Anchor::Value,
            format!(
                "at most {MAX_MATERIALS} materials are supported, and this deck defines {}",
                input.materials.len()
            ),
        ));
    }
    let mut materials = Vec::with_capacity(input.materials.len());
    let mut seen: HashMap<String, usize> = HashMap::new();
    for (i, m) in input.materials.into_iter().enumerate() {
        let base = KeyPath::root().key("materials").index(i);
        if m.name.trim().is_empty() {
            return Err(ctx.error(
                DeckErrorKind::WrongType,
                &base.key("name"),
                Anchor::Value,
                "expected a non-empty material name".to_string(),
            ));
        }
        if let Some(&first) = seen.get(&m.name) {
            return Err(ctx.error(
                DeckErrorKind::Conflict,
                &base.key("name"),
                Anchor::Value,
                format!(
                    "material name `{}` is already used by materials[{first}]; names must be unique",
                    m.name
                ),
            ));
        }
        seen.insert(m.name.clone(), i);

        let (eos, source) = match (m.library, m.eos) {
            (Some(_), Some(_)) => {
                return Err(ctx.error(
                    DeckErrorKind::Conflict,
                    &base.key("library"),
                    Anchor::Value,
                    format!(
                        "material `{}` gives both `library` and `eos`: expected one of them, \
                         `library = \"<name>\"` or an `[materials.eos]` table",
                        m.name
                    ),
                ))
            }
            (None, None) => {
                return Err(ctx.error(
                    DeckErrorKind::MissingKey,
                    &base.key("eos"),
                    Anchor::Parent,
                    format!(
                        "material `{}` has neither `library` nor `eos`: expected one of them, \
                         `library = \"<name>\"` or an `[materials.eos]` table",
                        m.name
                    ),
                ))
            }
            (Some(lib), None) => {
                if m.source.is_some() {
                    return Err(ctx.error(
                        DeckErrorKind::Conflict,
                        &base.key("source"),
                        Anchor::Value,
                        format!(
                            "material `{}` takes its source from library entry `{lib}`; \
                             `source` goes only with an explicit `[materials.eos]` table",
                            m.name
                        ),
                    ));
                }
                let Some(entry) = materials::lookup(&lib) else {
                    return Err(ctx.error(
                        DeckErrorKind::UnknownMaterial,
                        &base.key("library"),
                        Anchor::Value,
                        format!(
                            "unknown library material `{lib}`; known: {}",
                            library_names()
                        ),
                    ));
                };
                if let Err(e) = entry.eos.validate() {
                    return Err(ctx.error(
                        DeckErrorKind::Unphysical,
                        &base.key("library"),
                        Anchor::Value,
                        format!("library entry `{lib}` is invalid: {e}"),
                    ));
                }
                (entry.eos.clone(), Some(entry.source.to_string()))
            }
            (None, Some(eos)) => {
                if let Err(e) = eos.validate() {
                    return Err(ctx.param_error(&base.key("eos"), &e));
                }
                (eos, m.source)
            }
        };

        let strength = m.strength.unwrap_or_default();
        if let Err(e) = strength.validate() {
            return Err(ctx.param_error(&base.key("strength"), &e));
        }
        if let Some(s) = m.shock_slope {
            if s <= 0.0 {
                return Err(ctx.param_error(
                    &base,
                    &ParamError::new(
                        "shock_slope",
                        format!("expected a shock slope dU_s/du_p > 0 (e.g. 1.37), got {s}"),
                    ),
                ));
            }
        }
        materials.push(Material {
            name: m.name,
            source,
            eos,
            strength,
            background: m.background,
            shock_slope: m.shock_slope,
        });
    }

    let mesh = match input.mesh {
        Some(m) => Some(sections::mesh(ctx, m)?),
        None => None,
    };
    if mesh.is_some() && run.end_time.is_none() {
        return Err(ctx.error(
            DeckErrorKind::MissingKey,
            &run_path.key("end_time"),
            Anchor::Parent,
            "a run on a mesh needs `end_time` in [run] (e.g. end_time = \"100 us\")".to_string(),
        ));
    }
    let boundaries = sections::boundaries(ctx, input.boundaries, mesh.as_ref(), &materials)?;
    let mut hydro = sections::hydro(ctx, input.hydro)?;
    let regions = sections::regions(ctx, input.regions, mesh.as_ref(), &materials)?;
    if hydro.fill_speed_cap.is_none() {
        // Default cap: the largest initial speed of any region (decision note 0010).
        let fastest = regions
            .iter()
            .map(|r| {
                let v2: f64 = r.velocity.iter().map(|v| v * v).sum();
                v2.sqrt().max(r.radial_velocity.unwrap_or(0.0).abs())
            })
            .fold(0.0f64, f64::max);
        if fastest > 0.0 {
            hydro.fill_speed_cap = Some(fastest);
        }
    }
    let output = sections::output(ctx, input.output, &run)?;
    let amr = sections::amr(ctx, input.amr, &materials)?;
    let diagnostics = sections::diagnostics(ctx, input.diagnostics, mesh.as_ref(), &materials)?;

    Ok(Deck {
        version: DECK_VERSION,
        run,
        mesh,
        boundaries,
        hydro,
        materials,
        regions,
        output,
        amr,
        diagnostics,
    })
}

fn default_run_name(file: &str) -> String {
    Path::new(file)
        .file_stem()
        .map(|s| s.to_string_lossy().into_owned())
        .filter(|s| !s.is_empty())
        .unwrap_or_else(|| "deck".to_string())
}

fn library_names() -> String {
    materials::names()
        .into_iter()
        .map(|n| format!("`{n}`"))
        .collect::<Vec<_>>()
        .join(", ")
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn default_run_name_is_the_file_stem() {
        assert_eq!(default_run_name("decks/al-al.toml"), "al-al");
        assert_eq!(default_run_name("x"), "x");
        assert_eq!(default_run_name(""), "deck");
    }
}
