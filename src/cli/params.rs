//! The parameter flags every subcommand shares, built from the spec tables, and the setup they
//! describe: defaults ← `--preset` ← `--params FILE` ← individual flags.

use clap::{Arg, ArgMatches, Command, value_parser};

use super::CliError;
use crate::model::spec::Spec;
use crate::model::{Burckhardt, Damping, Kappa, LuGre, Mode, Pacejka, StaticMap, Wheel};
use crate::sim::{Controller, Estimate, Friction, Integrator, Law, Scenario, Setup, presets};

/// Largest `--params` file read (bytes).
pub const PARAMS_FILE_MAX: u64 = 1 << 20;

fn spec_args<T>(specs: &'static [Spec<T>], heading: &'static str) -> impl Iterator<Item = Arg> {
    specs.iter().map(move |s| {
        let unit = if s.unit.is_empty() {
            "–".to_string()
        } else {
            s.unit.replace(' ', "·")
        };
        Arg::new(s.key)
            .long(s.flag)
            .value_name(unit)
            .value_parser(value_parser!(f64))
            .allow_negative_numbers(true)
            .help(format!("{}: {}", s.symbol, first_sentence(s.doc)))
            .help_heading(heading)
    })
}

fn first_sentence(doc: &str) -> String {
    let squashed = doc.split_whitespace().collect::<Vec<_>>().join(" ");
    match squashed.find(". ") {
        Some(i) => squashed[..=i].to_string(),
        None => squashed,
    }
}

fn names<T: Copy>(all: &[T], name: fn(T) -> &'static str) -> Vec<&'static str> {
    all.iter().map(|x| name(*x)).collect()
}

/// Add every parameter flag to `cmd`.
pub fn add_param_args(cmd: Command) -> Command {
    let choice = |id: &'static str, help: &'static str, values: Vec<&'static str>, heading| {
        Arg::new(id)
            .long(id)
            .value_parser(clap::builder::PossibleValuesParser::new(values))
            .help(help)
            .help_heading(heading)
    };
    cmd.arg(
        Arg::new("preset")
            .long("preset")
            .value_name("NAME")
            .help("Start from a named setup (see 'tirelab presets')")
            .help_heading("Setup"),
    )
    .arg(
        Arg::new("params")
            .long("params")
            .value_name("FILE.json")
            .help("Read a setup JSON (as 'tirelab params' writes and the app saves); missing keys take defaults")
            .conflicts_with("preset")
            .help_heading("Setup"),
    )
    .args(spec_args(LuGre::SPECS, "LuGre and road"))
    .arg(
        Arg::new("kappa")
            .long("kappa")
            .value_name("1/m|ss")
            .help("κ of the average lumped model: a constant (1/m) or 'ss' for κ_ss matched to (12)")
            .help_heading("LuGre and road"),
    )
    .arg(
        Arg::new("cells")
            .long("cells")
            .value_name("N")
            .value_parser(value_parser!(usize))
            .help("N: cells of the discretised distributed model (13)-(17)")
            .help_heading("LuGre and road"),
    )
    .arg(choice(
        "damping",
        "Reading of σ1's rate in the distributed model: partial (∂δz/∂t) or bristle (the 1999 γ)",
        names(&Damping::ALL, Damping::name),
        "LuGre and road",
    ))
    .args(spec_args(Pacejka::SPECS, "Magic formula"))
    .args(spec_args(Burckhardt::SPECS, "Burckhardt"))
    .args(spec_args(Wheel::SPECS, "Wheel"))
    .args(spec_args(Controller::SPECS, "Controller"))
    .arg(choice(
        "controller",
        "Switching law: sat (k·sat(S/Φ)), sgn (k·sgn(S)) or off (constant --torque)",
        names(&Law::ALL, Law::name),
        "Controller",
    ))
    .arg(
        Arg::new("estimate")
            .long("estimate")
            .value_name("plant|MAP")
            .help("Force the controller believes: the plant's own, or a static map's")
            .help_heading("Controller"),
    )
    .args(spec_args(Scenario::SPECS, "Scenario"))
    .arg(
        Arg::new("omega0")
            .long("omega0")
            .value_name("rad/s")
            .value_parser(value_parser!(f64))
            .allow_negative_numbers(true)
            .help("ω(0), overriding --s0")
            .help_heading("Scenario"),
    )
    .arg(choice(
        "mode",
        "driving (traction) or braking",
        names(&Mode::ALL, Mode::name),
        "Scenario",
    ))
    .arg(choice(
        "friction",
        "Friction the wheel obeys: static (a map, see --static-map) or a dynamic model",
        names(&Friction::ALL, Friction::name),
        "Scenario",
    ))
    .arg(choice(
        "static-map",
        "Map used by --friction static",
        names(&StaticMap::ALL, StaticMap::name),
        "Scenario",
    ))
    .arg(choice(
        "integrator",
        "fixed (ROS2 at --dt) or adaptive (ROS2 with error control to --rtol)",
        names(&Integrator::ALL, Integrator::name),
        "Scenario",
    ))
    .arg(
        Arg::new("max-steps")
            .long("max-steps")
            .value_name("N")
            .value_parser(value_parser!(usize))
            .help("Most steps a run may take")
            .help_heading("Scenario"),
    )
    .arg(
        Arg::new("rig")
            .long("rig")
            .action(clap::ArgAction::SetTrue)
            .help("Test rig: hold v and ω at their initial values; only the friction evolves")
            .help_heading("Scenario"),
    )
    .arg(
        Arg::new("samples")
            .long("samples")
            .value_name("N")
            .value_parser(value_parser!(usize))
            .help("Most rows recorded (evenly in time)")
            .help_heading("Scenario"),
    )
}

fn apply_specs<T>(specs: &'static [Spec<T>], m: &ArgMatches, target: &mut T) {
    for s in specs {
        if let Some(&x) = m.get_one::<f64>(s.key) {
            (s.set)(target, x);
        }
    }
}

/// The setup the flags describe, validated.
pub fn setup_from(m: &ArgMatches) -> Result<Setup, CliError> {
    let mut setup = match m.get_one::<String>("preset") {
        Some(name) => presets::find(name).map(|p| p.setup()).ok_or_else(|| {
            let known: Vec<_> = presets::all().iter().map(|p| p.name).collect();
            CliError::usage(format!(
                "unknown preset '{name}' (known: {})",
                known.join(", ")
            ))
        })?,
        None => Setup::default(),
    };
    if let Some(path) = m.get_one::<String>("params") {
        let text = read_limited(path)?;
        setup =
            Setup::from_json_strict(&text).map_err(|e| CliError::usage(format!("{path}: {e}")))?;
    }
    apply_specs(LuGre::SPECS, m, &mut setup.lugre);
    apply_specs(Pacejka::SPECS, m, &mut setup.pacejka);
    apply_specs(Burckhardt::SPECS, m, &mut setup.burckhardt);
    apply_specs(Wheel::SPECS, m, &mut setup.wheel);
    apply_specs(Controller::SPECS, m, &mut setup.controller);
    apply_specs(Scenario::SPECS, m, &mut setup.scenario);
    if let Some(k) = m.get_one::<String>("kappa") {
        setup.lugre.kappa = match k.as_str() {
            "ss" => Kappa::SteadyState,
            other => Kappa::Constant(other.parse::<f64>().map_err(|_| {
                CliError::usage(format!(
                    "--kappa takes a number (1/m) or 'ss', not '{other}'"
                ))
            })?),
        };
    }
    if let Some(&n) = m.get_one::<usize>("cells") {
        setup.lugre.cells = n;
    }
    let pick = |id: &str| m.get_one::<String>(id).map(String::as_str);
    if let Some(d) = pick("damping").and_then(Damping::from_name) {
        setup.lugre.damping = d;
    }
    if let Some(l) = pick("controller").and_then(Law::from_name) {
        setup.controller.law = l;
    }
    if let Some(e) = pick("estimate") {
        setup.controller.estimate = Estimate::from_name(e).ok_or_else(|| {
            CliError::usage(format!(
                "--estimate takes 'plant' or a static map ({}), not '{e}'",
                names(&StaticMap::ALL, StaticMap::name).join(", ")
            ))
        })?;
    }
    if let Some(&w) = m.get_one::<f64>("omega0") {
        setup.scenario.omega0 = Some(w);
    }
    if let Some(x) = pick("mode").and_then(Mode::from_name) {
        setup.scenario.mode = x;
    }
    if let Some(x) = pick("friction").and_then(Friction::from_name) {
        setup.scenario.friction = x;
    }
    if let Some(x) = pick("static-map").and_then(StaticMap::from_name) {
        setup.scenario.static_map = x;
    }
    if let Some(x) = pick("integrator").and_then(Integrator::from_name) {
        setup.scenario.integrator = x;
    }
    if let Some(&n) = m.get_one::<usize>("max-steps") {
        setup.scenario.max_steps = n;
    }
    if m.get_flag("rig") {
        setup.scenario.rig = true;
    }
    if let Some(&n) = m.get_one::<usize>("samples") {
        setup.scenario.samples = n;
    }
    setup
        .validate()
        .map_err(|e| CliError::usage(e.to_string()))?;
    Ok(setup)
}

/// Read a text file of at most [`PARAMS_FILE_MAX`] bytes.
pub fn read_limited(path: &str) -> Result<String, CliError> {
    read_limited_to(path, PARAMS_FILE_MAX)
}

/// Read a text file of at most `limit` bytes, with one-sentence errors.
pub fn read_limited_to(path: &str, limit: u64) -> Result<String, CliError> {
    use std::io::Read;
    let file = std::fs::File::open(path)
        .map_err(|e| CliError::usage(format!("cannot read {path}: {e}")))?;
    let mut text = String::new();
    file.take(limit + 1)
        .read_to_string(&mut text)
        .map_err(|e| CliError::usage(format!("cannot read {path}: {e}")))?;
    if text.len() as u64 > limit {
        return Err(CliError::usage(format!(
            "{path} is larger than the {limit}-byte limit"
        )));
    }
    Ok(text)
}
