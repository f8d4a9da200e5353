//! Composition against the same model written out flat by hand, and its errors.

#![allow(clippy::result_large_err)]

use bodyvib_core::model::ModelErrorKind;
use bodyvib_core::{Model, presets};

/// seated7-on-cushion, written as one flat file: the occupant's energies with
/// its seat symbol q0 replaced by the seat pan zs, plus the cushion.
fn flat() -> Model {
    let occupant = presets::preset("seated7").unwrap().text;
    let mut text = occupant
        .replace("q0", "zs")
        .replace(
            "inputs = [ { name = \"seat\", symbol = \"zs\", unit = \"m\", description = \"vertical seat displacement\" } ]",
            "inputs = [ { name = \"floor\", symbol = \"zf\", unit = \"m\" } ]",
        )
        .replace("coordinates = [\n", "coordinates = [\n  { name = \"zs\" },\n")
        .replace("inertias = [\n", "inertias = [\n  { value = \"ms\", motion = \"zs\" },\n")
        .replace("elements = [\n", "elements = [\n  { stiffness = \"kc\", damping = \"cc\", stretch = \"zs - zf\" },\n");
    text.push_str("ms = 4.0\nkc = 60000.0\ncc = 900.0\n");
    Model::from_toml(&text, "flat").unwrap()
}

#[test]
fn the_composite_equals_the_flat_model() {
    let composite = presets::load("seated7-on-cushion")
        .unwrap()
        .assemble()
        .unwrap();
    let flat = flat().assemble().unwrap();
    let names: Vec<&str> = composite
        .coordinates
        .iter()
        .map(|c| c.name.as_str())
        .collect();
    assert_eq!(names[..3], ["zs", "occupant.x1", "occupant.z1"]);
    assert_eq!(composite.inputs.len(), 1);
    assert_eq!(composite.inputs[0].name, "floor");
    for (a, b) in [
        (&composite.mass, &flat.mass),
        (&composite.damping, &flat.damping),
        (&composite.stiffness, &flat.stiffness),
    ] {
        for i in 0..8 {
            for j in 0..8 {
                assert!(
                    (a.qq[(i, j)] - b.qq[(i, j)]).abs() <= 1e-12 * b.qq[(i, j)].abs().max(1.0),
                    "({i},{j})"
                );
            }
            assert!((a.qu[(i, 0)] - b.qu[(i, 0)]).abs() <= 1e-12 * b.qu[(i, 0)].abs().max(1.0));
        }
        assert!((a.uu[(0, 0)] - b.uu[(0, 0)]).abs() <= 1e-12 * b.uu[(0, 0)].abs().max(1.0));
    }
    let head = composite
        .outputs
        .iter()
        .find(|o| o.name == "occupant.head_vertical")
        .unwrap();
    let flat_head = flat
        .outputs
        .iter()
        .find(|o| o.name == "head_vertical")
        .unwrap();
    assert_eq!(head.coordinate_gains, flat_head.coordinate_gains);
    assert_eq!(head.unit, "m");
}

/// A seat that moves the occupant by a mix of host coordinate and input
/// (`seat = "0.5*zs + 0.5*zf"`, a lever): the attachment's sparse rows of J
/// with coefficients other than one give the flat model's matrices, with q0
/// replaced by the same mix; and the input-input blocks stay symmetric.
#[test]
fn a_mixed_seat_motion_equals_the_flat_model() {
    let occupant = presets::preset("seated7").unwrap().text;
    let mut text = occupant
        .replace("q0", "(0.5*zs + 0.5*zf)")
        .replace(
            "inputs = [ { name = \"seat\", symbol = \"(0.5*zs + 0.5*zf)\", unit = \"m\", description = \"vertical seat displacement\" } ]",
            "inputs = [ { name = \"floor\", symbol = \"zf\", unit = \"m\" } ]",
        )
        .replace("coordinates = [\n", "coordinates = [\n  { name = \"zs\" },\n")
        .replace("inertias = [\n", "inertias = [\n  { value = \"ms\", motion = \"zs\" },\n")
        .replace("elements = [\n", "elements = [\n  { stiffness = \"kc\", damping = \"cc\", stretch = \"zs - zf\" },\n");
    text.push_str("ms = 4.0\nkc = 60000.0\ncc = 900.0\n");
    let flat = Model::from_toml(&text, "flat").unwrap().assemble().unwrap();
    let host = "format = \"bodyvib-model/1\"\ncoordinates = [{ name = \"zs\" }]\n\
        inputs = [{ name = \"floor\", symbol = \"zf\" }]\n\
        inertias = [{ value = 4.0, motion = \"zs\" }]\n\
        elements = [{ stiffness = 60000.0, damping = 900.0, stretch = \"zs - zf\" }]\n\
        [[attach]]\nmodel = \"seated7\"\nprefix = \"o\"\ninputs = { seat = \"0.5*zs + 0.5*zf\" }\n";
    let composite = Model::from_toml(host, "lever").unwrap().assemble().unwrap();
    for (a, b) in [
        (&composite.mass, &flat.mass),
        (&composite.damping, &flat.damping),
        (&composite.stiffness, &flat.stiffness),
    ] {
        let near = |x: f64, y: f64| (x - y).abs() <= 1e-12 * y.abs().max(1.0);
        for i in 0..8 {
            for j in 0..8 {
                assert!(near(a.qq[(i, j)], b.qq[(i, j)]), "({i},{j})");
                assert_eq!(a.qq[(i, j)], a.qq[(j, i)]);
            }
            assert!(near(a.qu[(i, 0)], b.qu[(i, 0)]), "qu {i}");
        }
        assert!(near(a.uu[(0, 0)], b.uu[(0, 0)]));
    }
}

#[test]
fn the_quarter_car_carries_every_mass() {
    let sys = presets::load("ride-quarter-car")
        .unwrap()
        .assemble()
        .unwrap();
    let modes = bodyvib_core::modal::undamped_modes(&sys).unwrap();
    let total = 40.0 + 300.0 + 15.0 + 4.0 + 68.6;
    assert!((modes.static_mass[0].unwrap() - total).abs() < 1e-8 * total);
}

fn err(text: &str, dir: &std::path::Path) -> bodyvib_core::ModelError {
    let path = dir.join("host.toml");
    std::fs::write(&path, text).unwrap();
    match Model::from_path(&path).and_then(|m| m.assemble()) {
        Err(e) => e,
        Ok(_) => panic!("no error for:\n{text}"),
    }
}

const HOST: &str = "format = \"bodyvib-model/1\"\ncoordinates = [{ name = \"zs\" }]\ninputs = [{ name = \"floor\", symbol = \"zf\" }]\n\
    inertias = [{ value = 4, motion = \"zs\" }]\nelements = [{ stiffness = 6e4, stretch = \"zs - zf\" }]\n";

#[test]
fn attach_errors() {
    let dir = tempfile::tempdir().unwrap();
    let d = dir.path();
    let e = err(
        &format!("{HOST}[[attach]]\nmodel = \"nosuch\"\nprefix = \"o\"\n"),
        d,
    );
    assert_eq!(e.kind, ModelErrorKind::UnknownModel("nosuch".into()));
    assert!(
        e.to_string().contains(
            "host.toml:7:9: attach[1] `o`.model: no preset or model file `nosuch` to attach"
        ),
        "{e}"
    );
    let e = err(
        &format!(
            "{HOST}[[attach]]\nmodel = \"seated7\"\nprefix = \"o\"\ninputs = {{ sit = \"zs\" }}\n"
        ),
        d,
    );
    assert!(
        e.to_string()
            .contains("the attached model has no input `sit` (inputs: seat)"),
        "{e}"
    );
    let e = err(
        &format!(
            "{HOST}[[attach]]\nmodel = \"seated7\"\nprefix = \"o\"\ninputs = {{ seat = \"zs*zs\" }}\n"
        ),
        d,
    );
    assert!(e.to_string().contains("is not linear"), "{e}");
    let e = err(
        &format!(
            "{HOST}[[attach]]\nmodel = \"seated7\"\nprefix = \"o\"\ninputs = {{ seat = \"zs + 1\" }}\n"
        ),
        d,
    );
    assert!(matches!(e.kind, ModelErrorKind::ConstantTerm(_)), "{e}");
    // Two occupants under one prefix clash.
    let twice = format!(
        "{HOST}[[attach]]\nmodel = \"seated7\"\nprefix = \"o\"\ninputs = {{ seat = \"zs\" }}\n[[attach]]\nmodel = \"seated7\"\nprefix = \"o\"\ninputs = {{ seat = \"zs\" }}\n"
    );
    assert!(matches!(
        err(&twice, d).kind,
        ModelErrorKind::Duplicate { .. }
    ));
    // A cycle: a attaches b attaches a.
    std::fs::write(
        d.join("a.toml"),
        format!("{HOST}[[attach]]\nmodel = \"b.toml\"\nprefix = \"b\"\n"),
    )
    .unwrap();
    std::fs::write(
        d.join("b.toml"),
        format!("{HOST}[[attach]]\nmodel = \"a.toml\"\nprefix = \"a\"\n"),
    )
    .unwrap();
    let e = Model::from_path(&d.join("a.toml")).unwrap_err();
    assert!(
        e.to_string()
            .contains("models attach each other in a cycle"),
        "{e}"
    );
    // An error inside the attached file is reported with both places.
    std::fs::write(d.join("bad.toml"), "format = \"bodyvib-model/1\"\ncoordinates = [{ name = \"z\" }]\ninertias = [{ value = -1, motion = \"z\" }]\n").unwrap();
    let path = d.join("host2.toml");
    std::fs::write(
        &path,
        format!("{HOST}[[attach]]\nmodel = \"bad.toml\"\nprefix = \"b\"\n"),
    )
    .unwrap();
    let e = Model::from_path(&path)
        .unwrap()
        .assemble()
        .unwrap_err()
        .to_string();
    assert!(
        e.contains("host2.toml") && e.contains("bad.toml:3:23") && e.contains("negative"),
        "{e}"
    );
    // Unmapped inputs stay inputs of the composite, prefixed.
    std::fs::write(
        &path,
        format!("{HOST}[[attach]]\nmodel = \"seated7\"\nprefix = \"o\"\n"),
    )
    .unwrap();
    let sys = Model::from_path(&path).unwrap().assemble().unwrap();
    let inputs: Vec<&str> = sys.inputs.iter().map(|u| u.name.as_str()).collect();
    assert_eq!(inputs, ["floor", "o.seat"]);
}

/// The host's own entries may act on attached coordinates: a fore-aft
/// backrest spring on the occupant. x1 is decoupled in seated7, so its
/// frequency is √((k1x + k4x + k_back)/Σm) in closed form.
#[test]
fn host_entries_act_on_attached_coordinates() {
    let text = format!(
        "{}[[attach]]\nmodel = \"seated7\"\nprefix = \"occupant\"\ninputs = {{ seat = \"zs\" }}\n",
        HOST.replace(
            "elements = [{ stiffness = 6e4, stretch = \"zs - zf\" }]",
            "elements = [{ stiffness = 6e4, stretch = \"zs - zf\" }, { name = \"backrest\", stiffness = 5000, stretch = \"occupant.x1\" }]\n\
             outputs = [{ name = \"torso_fore_aft\", unit = \"m\", motion = \"occupant.x1\" }]"
        )
    );
    let sys = Model::from_toml(&text, "host").unwrap().assemble().unwrap();
    let modes = bodyvib_core::modal::undamped_modes(&sys).unwrap();
    let x1 = sys
        .coordinates
        .iter()
        .position(|c| c.name == "occupant.x1")
        .unwrap();
    let mode = modes.modes.iter().find(|m| m.dominant == x1).unwrap();
    let expected = ((905.0f64 + 614.0 + 5000.0) / 68.6).sqrt();
    assert!(
        (mode.omega_rad_s / expected - 1.0).abs() < 1e-10,
        "{} vs {expected}",
        mode.omega_rad_s
    );
    let out = sys
        .outputs
        .iter()
        .find(|o| o.name == "torso_fore_aft")
        .unwrap();
    assert_eq!(out.coordinate_gains[x1], 1.0);
    // An unknown attached name is still an error.
    let bad = text.replace("occupant.x1\" }]\n", "occupant.x9\" }]\n");
    assert!(Model::from_toml(&bad, "host").is_err());
}

/// `[[attach]] parameters` set the attached model's parameters from the
/// host's: k1x = 2·kx doubles the pelvis fore-aft spring, so the decoupled
/// fore-aft mode is √((2·905 + 614)/Σm); a host sweep of kx follows through.
#[test]
fn host_sets_attached_parameters() {
    let text = format!(
        "{HOST}parameters = {{ kx = 905 }}\n[[attach]]\nmodel = \"seated7\"\nprefix = \"occupant\"\n\
         inputs = {{ seat = \"zs\" }}\nparameters = {{ k1x = \"2*kx\" }}\n"
    );
    let model = Model::from_toml(&text, "host").unwrap();
    let fore_aft = |values: &bodyvib_core::model::ParameterValues| {
        let sys = model.assemble_with(values).unwrap();
        let x1 = sys
            .coordinates
            .iter()
            .position(|c| c.name == "occupant.x1")
            .unwrap();
        let modes = bodyvib_core::modal::undamped_modes(&sys).unwrap();
        modes
            .modes
            .iter()
            .find(|m| m.dominant == x1)
            .unwrap()
            .omega_rad_s
    };
    let expected = ((2.0 * 905.0f64 + 614.0) / 68.6).sqrt();
    let got = fore_aft(&model.parameter_values().unwrap());
    assert!((got / expected - 1.0).abs() < 1e-10, "{got} vs {expected}");
    let scaled = model.parameter_values_scaled(&[1.5]).unwrap();
    let expected = ((3.0 * 905.0f64 + 614.0) / 68.6).sqrt();
    let got = fore_aft(&scaled);
    assert!((got / expected - 1.0).abs() < 1e-10, "{got} vs {expected}");
    // The host's parameter is used, so not reported unused.
    assert!(model.unused_parameters().is_empty());
}

#[test]
fn attached_parameter_errors() {
    let dir = tempfile::tempdir().unwrap();
    let d = dir.path();
    let base = format!(
        "{HOST}[[attach]]\nmodel = \"seated7\"\nprefix = \"o\"\ninputs = {{ seat = \"zs\" }}\n"
    );
    let e = err(&format!("{base}parameters = {{ k9 = 1 }}\n"), d);
    let msg = e.to_string();
    assert!(
        msg.contains("the attached model has no parameter `k9` (parameters: m1,"),
        "{msg}"
    );
    assert!(msg.contains("attach[1] `o`.parameters.k9"), "{msg}");
    let e = err(&format!("{base}parameters = {{ m1 = \"mq\" }}\n"), d);
    assert!(e.to_string().contains("mq"), "{e}");
    // A motion is not a value.
    let e = err(&format!("{base}parameters = {{ m1 = \"zs\" }}\n"), d);
    assert!(e.to_string().contains("zs"), "{e}");
}

/// A resolver that serves attached models from memory.
struct InMemory(Vec<(&'static str, String)>);

impl bodyvib_core::model::attach::Resolve for InMemory {
    fn resolve(
        &self,
        spec: &str,
        _from: &str,
    ) -> Result<bodyvib_core::model::attach::Resolved, bodyvib_core::model::attach::ReadError> {
        self.0
            .iter()
            .find(|(name, _)| *name == spec)
            .map(|(name, text)| bodyvib_core::model::attach::Resolved {
                text: text.clone(),
                origin: format!("memory {name}"),
            })
            .ok_or_else(|| bodyvib_core::model::attach::ReadError::NotFound(spec.into()))
    }
}

#[test]
fn attachments_come_from_the_resolver_given() {
    use bodyvib_core::model::attach::Files;
    let host = bodyvib_core::presets::preset("seated7-on-cushion")
        .unwrap()
        .text;
    let seated7 = bodyvib_core::presets::preset("seated7").unwrap().text;
    // The same composite, its occupant from memory rather than the presets.
    let memory = InMemory(vec![("seated7", seated7.to_string())]);
    let a = Model::from_toml_with(host, "host", &memory)
        .unwrap()
        .assemble()
        .unwrap();
    let b = Model::from_toml(host, "host").unwrap().assemble().unwrap();
    assert_eq!(a.n(), b.n());
    assert_eq!(a.undamped_modes().unwrap(), b.undamped_modes().unwrap());
    // Files alone do not know the presets by name.
    let err = Model::from_toml_with(host, "host", &Files::default()).unwrap_err();
    assert!(
        err.to_string()
            .contains("no preset or model file `seated7` to attach"),
        "{err}"
    );
}
