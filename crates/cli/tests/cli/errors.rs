//! Every error a user can provoke: one line on stderr, `bodyvib: error: `,
//! the file (with line:column and entry where they apply) and the reason.

use std::path::PathBuf;

use crate::util::{BASE, Dir, Run, at, bodyvib, position, variant};

/// Writes `text` as `model.toml` into a fresh directory and runs `check` on it.
pub fn check(text: &str) -> (Dir, PathBuf, Run) {
    let dir = Dir::new();
    let path = dir.write("model.toml", text);
    let run = bodyvib(&["check".as_ref(), path.as_os_str()]);
    (dir, path, run)
}

#[track_caller]
fn assert_starts(message: &str, prefix: &str) {
    assert!(
        message.starts_with(prefix),
        "the message does not start with {prefix:?}:\n{message}"
    );
}

// ---------------------------------------------------------------- TOML level

#[test]
fn the_base_model_is_valid() {
    let (_dir, path, run) = check(BASE);
    let out = run.ok();
    assert!(
        out.starts_with(&format!("{}: ok: 2 coordinates", path.display())),
        "{out}"
    );
}

#[test]
fn malformed_toml_gives_line_and_column() {
    let text = variant(&[("l1 = 0.4", "l1 = = 0.4")]);
    let (_dir, path, run) = check(&text);
    let message = run.error_with(&["`=`"]);
    // The second `=` is the culprit.
    assert_starts(message, &at(&path, &text, "= = 0.4", 2));
}

#[test]
fn unterminated_string_gives_line_and_column() {
    let text = variant(&[(r#"{ name = "hip","#, r#"{ name = "hip,"#)]);
    let (_dir, path, run) = check(&text);
    let message = run.error();
    let (line, _) = position(&text, r#""hip,"#, 0);
    assert_starts(message, &format!("{}:{line}:", path.display()));
}

#[test]
fn wrong_format_value() {
    let text = variant(&[("bodyvib-model/1", "bodyvib-model/2")]);
    let (_dir, path, run) = check(&text);
    let message = run.error_with(&[
        "unsupported format",
        "`bodyvib-model/2`",
        "`bodyvib-model/1`",
    ]);
    assert_starts(
        message,
        &format!("{}format: ", at(&path, &text, "\"bodyvib-model/2\"", 0)),
    );
}

#[test]
fn missing_format() {
    let text = variant(&[("format = \"bodyvib-model/1\"\n", "")]);
    let (_dir, path, run) = check(&text);
    let message = run.error_with(&["missing", "`format`"]);
    assert_starts(message, &format!("{}:", path.display()));
}

#[test]
fn unknown_key_is_a_typo() {
    let text = variant(&[(r#"stiffness = "k1""#, r#"stifness = "k1""#)]);
    let (_dir, path, run) = check(&text);
    let message = run.error_with(&["unknown field `stifness`", "`stiffness`"]);
    assert_starts(message, &at(&path, &text, "stifness", 0));
}

#[test]
fn unknown_top_level_key() {
    let text = variant(&[("[parameters]", "elemnts = []\n\n[parameters]")]);
    let (_dir, path, run) = check(&text);
    let message = run.error_with(&["unknown field `elemnts`"]);
    assert_starts(message, &format!("{}:", path.display()));
}

#[test]
fn nan_literal_is_not_finite() {
    let text = variant(&[("kt1 = 200.0", "kt1 = nan")]);
    let (_dir, path, run) = check(&text);
    let message = run.error_with(&["not a finite number"]);
    assert_starts(message, &at(&path, &text, "nan", 0));
}

#[test]
fn inf_literal_is_not_finite() {
    let text = variant(&[("kt1 = 200.0", "kt1 = inf")]);
    let (_dir, path, run) = check(&text);
    let message = run.error_with(&["inf", "not a finite number"]);
    assert_starts(message, &at(&path, &text, "inf", 0));
}

#[test]
fn wrong_value_type() {
    let text = variant(&[(r#"stretch = "th1""#, "stretch = true")]);
    let (_dir, path, run) = check(&text);
    let message = run.error_with(&["boolean", "expected a number or an expression string"]);
    assert_starts(message, &at(&path, &text, "true", 0));
}

#[test]
fn integer_too_large_for_toml() {
    let text = variant(&[("kt1 = 200.0", "kt1 = 99999999999999999999")]);
    let (_dir, path, run) = check(&text);
    let message = run.error_with(&["99999999999999999999"]);
    assert_starts(message, &at(&path, &text, "99999999999999999999", 0));
}

// ---------------------------------------------------------------- names

#[test]
fn no_coordinates() {
    let text = variant(&[(
        "coordinates = [\n  { name = \"z1\", unit = \"m\" },\n  { name = \"th1\", unit = \"rad\" },\n]",
        "coordinates = []",
    )]);
    let (_dir, path, run) = check(&text);
    let message = run.error_with(&["no coordinates"]);
    assert_starts(message, &format!("{}: ", path.display()));
}

#[test]
fn no_coordinates_key_at_all() {
    let text = variant(&[(
        "coordinates = [\n  { name = \"z1\", unit = \"m\" },\n  { name = \"th1\", unit = \"rad\" },\n]",
        "",
    )]);
    let (_dir, path, run) = check(&text);
    let message = run.error_with(&["no coordinates"]);
    assert_starts(message, &format!("{}: ", path.display()));
}

#[test]
fn duplicate_coordinate_name() {
    let text = variant(&[(
        r#"{ name = "th1", unit = "rad" }"#,
        r#"{ name = "z1", unit = "rad" }"#,
    )]);
    let (_dir, path, run) = check(&text);
    let message = run.error_with(&["`z1` is already defined as coordinate 1"]);
    // Points at the second `z1` itself, inside its quotes.
    let prefix = at(&path, &text, r#"z1", unit = "rad""#, 0);
    assert_starts(message, &format!("{prefix}coordinates[2]: "));
}

#[test]
fn input_symbol_named_like_a_coordinate() {
    let text = variant(&[(r#"symbol = "q0""#, r#"symbol = "z1""#)]);
    let (_dir, path, run) = check(&text);
    let message = run.error_with(&["`z1` is already defined as coordinate 1"]);
    let prefix = at(&path, &text, r#"z1" }"#, 0);
    assert_starts(message, &format!("{prefix}inputs[1]: "));
}

#[test]
fn parameter_named_like_a_coordinate() {
    let text = variant(&[("kt1 = 200.0\n", "kt1 = 200.0\nz1 = 3\n")]);
    let (_dir, path, run) = check(&text);
    let message = run.error_with(&["`z1` is already defined as coordinate 1"]);
    // Points at the parameter's name.
    let prefix = at(&path, &text, "z1 = 3", 0);
    assert_starts(message, &format!("{prefix}parameters.z1: "));
}

#[test]
fn duplicate_output_name() {
    let text = variant(&[(
        "  { name = \"head\", unit = \"m\", motion = \"z1 + l1*th1\" },\n",
        "  { name = \"head\", unit = \"m\", motion = \"z1 + l1*th1\" },\n  { name = \"head\", motion = \"th1\" },\n",
    )]);
    let (_dir, path, run) = check(&text);
    let message = run.error_with(&["`head` is already defined as outputs[1] `head`"]);
    let prefix = at(&path, &text, r#"head", motion"#, 0);
    assert_starts(message, &format!("{prefix}outputs[2] `head`: "));
}

#[test]
fn duplicate_element_name() {
    let text = variant(&[(r#"name = "hip""#, r#"name = "seat-pelvis""#)]);
    let (_dir, path, run) = check(&text);
    let message =
        run.error_with(&["`seat-pelvis` is already defined as elements[1] `seat-pelvis`"]);
    let prefix = at(&path, &text, r#"seat-pelvis", stiffness = "kt1""#, 0);
    assert_starts(message, &format!("{prefix}elements[2] `seat-pelvis`: "));
}

#[test]
fn invalid_coordinate_name() {
    let text = variant(&[(
        r#"{ name = "th1", unit = "rad" }"#,
        r#"{ name = "z 1", unit = "rad" }"#,
    )]);
    let (_dir, path, run) = check(&text);
    let message = run.error_with(&["`z 1` is not a valid name"]);
    let prefix = at(&path, &text, r#"z 1""#, 0);
    assert_starts(message, &format!("{prefix}coordinates[2]: "));
}

#[test]
fn unknown_name_in_a_motion() {
    let text = variant(&[(r#"motion = "th1" }"#, r#"motion = "th2" }"#)]);
    let (_dir, path, run) = check(&text);
    let message = run.error_with(&["unknown name `th2`"]);
    let prefix = at(&path, &text, "th2", 0);
    assert_starts(
        message,
        &format!("{prefix}inertias[2] `pelvis-rot`.motion: "),
    );
}

#[test]
fn unknown_name_in_an_output() {
    let text = variant(&[("z1 + l1*th1", "z1 + l9*th1")]);
    let (_dir, path, run) = check(&text);
    let message = run.error_with(&["unknown name `l9`"]);
    let prefix = at(&path, &text, "l9", 0);
    assert_starts(message, &format!("{prefix}outputs[1] `head`.motion: "));
}

#[test]
fn unknown_name_in_a_stiffness() {
    let text = variant(&[(r#"stiffness = "kt1""#, r#"stiffness = "2 * kt2""#)]);
    let (_dir, path, run) = check(&text);
    let message = run.error_with(&["unknown name `kt2`"]);
    let prefix = at(&path, &text, "kt2", 0);
    assert_starts(message, &format!("{prefix}elements[2] `hip`.stiffness: "));
}

#[test]
fn unknown_name_in_a_parameter() {
    let text = variant(&[(r#"r1 = "l1 / 2""#, r#"r1 = "l2 / 2""#)]);
    let (_dir, path, run) = check(&text);
    let message = run.error_with(&["unknown name `l2`"]);
    let prefix = at(&path, &text, "l2 / 2", 0);
    assert_starts(message, &format!("{prefix}parameters.r1: "));
}

#[test]
fn cycle_among_parameters() {
    let text = variant(&[("l1 = 0.4", r#"l1 = "r1 * 2""#)]);
    let (_dir, path, run) = check(&text);
    let message = run.error_with(&["cycle", "r1 -> l1 -> r1"]);
    let prefix = at(&path, &text, "l1 / 2", 0);
    assert_starts(message, &format!("{prefix}parameters.r1: "));
}

#[test]
fn longer_cycle_and_self_reference() {
    let text = variant(&[(
        "kt1 = 200.0\n",
        "kt1 = \"a\"\na = \"b + 1\"\nb = \"2 * c\"\nc = \"kt1\"\n",
    )]);
    let (_dir, path, run) = check(&text);
    let message = run.error_with(&["cycle", "kt1 -> a -> b -> c -> kt1"]);
    let prefix = at(&path, &text, "\"a\"\n", 1);
    assert_starts(message, &format!("{prefix}parameters.kt1: "));

    let text = variant(&[("kt1 = 200.0\n", "kt1 = \"kt1 + 1\"\n")]);
    let (_dir, path, run) = check(&text);
    let message = run.error_with(&["cycle", "kt1 -> kt1"]);
    let prefix = at(&path, &text, "kt1 + 1", 0);
    assert_starts(message, &format!("{prefix}parameters.kt1: "));
}

// ---------------------------------------------------------------- expressions

#[test]
fn expression_syntax_error_points_at_the_operator() {
    let text = variant(&[("z1 + r1*th1", "z1 + * th1")]);
    let (_dir, path, run) = check(&text);
    let message = run.error_with(&["syntax error", "`*`"]);
    let prefix = at(&path, &text, "* th1", 0);
    assert_starts(message, &format!("{prefix}inertias[1] `pelvis`.motion: "));
}

#[test]
fn expression_syntax_error_in_a_parameter() {
    let text = variant(&[(r#"r1 = "l1 / 2""#, r#"r1 = "(l1 / 2""#)]);
    let (_dir, path, run) = check(&text);
    let message = run.error_with(&["syntax error", "`)`"]);
    let (line, col) = position(&text, "(l1 / 2", 0);
    // At the end of the expression, where `)` is missing.
    let prefix = format!("{}:{line}:{}: ", path.display(), col + "(l1 / 2".len());
    assert_starts(message, &format!("{prefix}parameters.r1: "));
}

#[test]
fn columns_count_characters_not_bytes() {
    // Multi-byte characters before the error on the same line.
    let text = variant(&[(
        r#"{ name = "pelvis", value = "m1", motion = "z1 + r1*th1" }"#,
        r#"{ name = "pelvé—x", value = "m1", motion = "z1 + * th1" }"#,
    )]);
    let (_dir, path, run) = check(&text);
    let message = run.error_with(&["syntax error", "`*`"]);
    let prefix = at(&path, &text, "* th1", 0);
    assert_starts(message, &format!("{prefix}inertias[1] `pelvé—x`.motion: "));
}

#[test]
fn empty_expression() {
    let text = variant(&[(r#"stretch = "th1""#, r#"stretch = "  ""#)]);
    let (_dir, path, run) = check(&text);
    let message = run.error_with(&["empty"]);
    let (line, _) = position(&text, r#""  ""#, 0);
    assert_starts(message, &format!("{}:{line}:", path.display()));
    assert!(message.contains("elements[2] `hip`.stretch: "), "{message}");
    // "expected an empty expression" says the opposite of what is wrong.
    assert!(
        !message.contains("expected an empty expression"),
        "misleading message: {message}"
    );
}

#[test]
fn non_linear_motion_names_the_term() {
    let text = variant(&[("z1 + r1*th1", "z1 + th1 * z1")]);
    let (_dir, path, run) = check(&text);
    let message = run.error_with(&["`th1 * z1`", "not linear"]);
    let prefix = at(&path, &text, "th1 * z1", 0);
    assert_starts(message, &format!("{prefix}inertias[1] `pelvis`.motion: "));
}

#[test]
fn non_linear_stretch_names_the_term() {
    let text = variant(&[("z1 - q0", "z1 - q0 * th1")]);
    let (_dir, path, run) = check(&text);
    let message = run.error_with(&["`q0 * th1`", "not linear"]);
    let prefix = at(&path, &text, "q0 * th1", 0);
    assert_starts(
        message,
        &format!("{prefix}elements[1] `seat-pelvis`.stretch: "),
    );
}

#[test]
fn square_in_a_stretch_is_not_linear() {
    let text = variant(&[(r#"stretch = "th1""#, r#"stretch = "th1^2""#)]);
    let (_dir, path, run) = check(&text);
    let message = run.error_with(&["`th1^2`", "not linear"]);
    let prefix = at(&path, &text, "th1^2", 0);
    assert_starts(message, &format!("{prefix}elements[2] `hip`.stretch: "));
}

#[test]
fn constant_term_in_a_stretch() {
    let text = variant(&[("z1 - q0", "z1 - q0 + 1")]);
    let (_dir, path, run) = check(&text);
    let message = run.error_with(&["constant term 1"]);
    let prefix = at(&path, &text, "z1 - q0 + 1", 0);
    assert_starts(
        message,
        &format!("{prefix}elements[1] `seat-pelvis`.stretch: "),
    );
}

#[test]
fn motion_that_is_zero() {
    let text = variant(&[(r#"motion = "th1" }"#, r#"motion = "th1 - th1" }"#)]);
    let (_dir, path, run) = check(&text);
    let message = run.error_with(&["does not depend on any coordinate or input"]);
    let prefix = at(&path, &text, "th1 - th1", 0);
    assert_starts(
        message,
        &format!("{prefix}inertias[2] `pelvis-rot`.motion: "),
    );
}

#[test]
fn parameter_referring_to_a_coordinate() {
    let text = variant(&[("kt1 = 200.0", r#"kt1 = "2 * z1""#)]);
    let (_dir, path, run) = check(&text);
    let message = run.error_with(&["`z1`", "coordinate or input", "cannot appear"]);
    let prefix = at(&path, &text, "z1\"\n", 0);
    assert_starts(message, &format!("{prefix}parameters.kt1: "));
}

#[test]
fn stiffness_referring_to_a_coordinate() {
    let text = variant(&[(r#"stiffness = "kt1""#, r#"stiffness = "kt1 * th1""#)]);
    let (_dir, path, run) = check(&text);
    let message = run.error_with(&["`th1`", "coordinate or input", "cannot appear"]);
    let prefix = at(&path, &text, "th1\", stretch", 0);
    assert_starts(message, &format!("{prefix}elements[2] `hip`.stiffness: "));
}

#[test]
fn division_by_zero_in_a_parameter() {
    let text = variant(&[("kt1 = 200.0", r#"kt1 = "200 / (l1 - 0.4)""#)]);
    let (_dir, path, run) = check(&text);
    let message = run.error_with(&["division by zero", "`200 / (l1 - 0.4)`"]);
    let prefix = at(&path, &text, "200 / (", 0);
    assert_starts(message, &format!("{prefix}parameters.kt1: "));
}

#[test]
fn overflowing_power_is_not_finite() {
    let text = variant(&[("kt1 = 200.0", r#"kt1 = "10^400""#)]);
    let (_dir, path, run) = check(&text);
    let message = run.error_with(&["`10^400`", "not a finite number"]);
    let prefix = at(&path, &text, "10^400", 0);
    assert_starts(message, &format!("{prefix}parameters.kt1: "));
}

// ---------------------------------------------------------------- values

#[test]
fn negative_mass() {
    let text = variant(&[("m1 = 10.0", "m1 = -10.0")]);
    let (_dir, path, run) = check(&text);
    let message = run.error_with(&["mass", "-10", "negative"]);
    let prefix = at(&path, &text, r#"m1", motion"#, 0);
    assert_starts(message, &format!("{prefix}inertias[1] `pelvis`.value: "));
}

#[test]
fn negative_stiffness() {
    let text = variant(&[("k1 = 1000.0", "k1 = -1000.0")]);
    let (_dir, path, run) = check(&text);
    let message = run.error_with(&["stiffness", "-1000", "negative"]);
    let prefix = at(&path, &text, r#"k1", damping"#, 0);
    assert_starts(
        message,
        &format!("{prefix}elements[1] `seat-pelvis`.stiffness: "),
    );
}

#[test]
fn negative_damping() {
    let text = variant(&[("c1 = 50.0", "c1 = -50.0")]);
    let (_dir, path, run) = check(&text);
    let message = run.error_with(&["damping", "-50", "negative"]);
    let prefix = at(&path, &text, r#"c1", stretch"#, 0);
    assert_starts(
        message,
        &format!("{prefix}elements[1] `seat-pelvis`.damping: "),
    );
}

#[test]
fn coordinate_without_inertia() {
    let text = variant(&[
        ("z1 + r1*th1", "z1"),
        (
            "  { name = \"pelvis-rot\", value = \"I1\", motion = \"th1\" },\n",
            "",
        ),
    ]);
    let (_dir, path, run) = check(&text);
    let message = run.error_with(&["`th1`", "no inertia", "singular"]);
    // Points at the coordinate's definition.
    let prefix = at(&path, &text, r#"th1", unit"#, 0);
    assert_starts(message, &format!("{prefix}coordinates[2]: "));
}

#[test]
fn linearly_dependent_inertias() {
    let text = r#"format = "bodyvib-model/1"
coordinates = [ { name = "z1" }, { name = "z2" } ]
inputs = [ { name = "seat", symbol = "q0" } ]
inertias = [
  { name = "a", value = 2, motion = "z1 + z2" },
  { name = "b", value = 3, motion = "2*z1 + 2*z2" },
]
elements = [
  { stiffness = 100, stretch = "z1 - q0" },
  { stiffness = 100, stretch = "z2 - z1" },
]
"#;
    let (_dir, path, run) = check(text);
    let message = run.error_with(&["singular", "`z2`"]);
    let prefix = at(&path, text, r#"z2" } ]"#, 0);
    assert_starts(message, &format!("{prefix}coordinates[2]: "));
}

#[test]
fn every_command_reports_a_broken_model_the_same_way() {
    let text = variant(&[("m1 = 10.0", "m1 = -10.0")]);
    let dir = Dir::new();
    let path = dir.write("model.toml", &text);
    let p = path.to_str().unwrap();
    let out = dir.path().join("out.txt");
    let o = out.to_str().unwrap();
    let runs = [
        bodyvib(&["check", p]),
        bodyvib(&["show", p]),
        bodyvib(&["show", p, "--format", "json", "--output", o]),
        bodyvib(&["modes", p]),
        bodyvib(&["modes", p, "--format", "csv", "--output", o]),
        bodyvib(&["frf", p]),
        bodyvib(&["frf", p, "--format", "json", "--output", o]),
    ];
    let first = runs[0]
        .error_with(&["mass (or rotary inertia) is -10, which is negative"])
        .to_string();
    assert_starts(&first, &format!("{p}:"));
    for run in &runs[1..] {
        assert_eq!(run.error(), first, "`bodyvib {}`", run.args.join(" "));
    }
    assert!(
        !out.exists(),
        "an output file was written for a broken model"
    );
    assert_eq!(dir.listing(), ["model.toml"]);
}

// ---------------------------------------------------------------- the command line

#[test]
fn nonexistent_model_path() {
    let dir = Dir::new();
    let path = dir.path().join("nosuch.toml");
    let p = path.to_str().unwrap();
    for args in [
        vec!["check", p],
        vec!["show", p],
        vec!["modes", p],
        vec!["frf", p],
    ] {
        let message = bodyvib(&args)
            .error_with(&["no such file", "seated7"])
            .to_string();
        assert_starts(&message, &format!("{p}: "));
    }
}

#[test]
fn a_directory_is_not_a_model() {
    let dir = Dir::new();
    let p = dir.path().to_str().unwrap();
    let message = bodyvib(&["check", p])
        .error_with(&["cannot read"])
        .to_string();
    assert_starts(&message, &format!("{p}: "));
}

#[test]
fn frf_unknown_input_lists_the_inputs() {
    let message = bodyvib(&["frf", "seated7", "--input", "nosuch"])
        .error_with(&["`nosuch`", "inputs: seat"])
        .to_string();
    assert_starts(&message, "seated7: ");

    let text = variant(&[(
        r#"inputs = [ { name = "seat", symbol = "q0" } ]"#,
        r#"inputs = [ { name = "seat", symbol = "q0" }, { name = "floor", symbol = "q1" } ]"#,
    )]);
    let dir = Dir::new();
    let path = dir.write("model.toml", &text);
    let p = path.to_str().unwrap();
    let message = bodyvib(&["frf", p, "--input", "nosuch"])
        .error_with(&["`nosuch`", "seat, floor"])
        .to_string();
    assert_starts(&message, &format!("{p}: "));
}

#[test]
fn frf_zero_frequency() {
    let message = bodyvib(&["frf", "seated7", "--frequencies", "0,1"])
        .error_with(&["frequency 0 Hz", "not positive"])
        .to_string();
    assert_starts(&message, "seated7: ");
}

#[test]
fn frf_negative_frequency_with_equals_sign() {
    let message = bodyvib(&["frf", "seated7", "--frequencies=-1"])
        .error_with(&["frequency -1 Hz", "not positive"])
        .to_string();
    assert_starts(&message, "seated7: ");
}

/// `--frequencies -1` as two words: the value must reach bodyvib's own check
/// (or at least fail on one line), not clap's multi-line usage error.
#[test]
fn frf_negative_frequency() {
    bodyvib(&["frf", "seated7", "--frequencies", "-1"]).error_with(&["-1", "not positive"]);
}

#[test]
fn frf_non_finite_frequencies() {
    bodyvib(&["frf", "seated7", "--frequencies", "1,nan"])
        .error_with(&["NaN", "not positive and finite"]);
    bodyvib(&["frf", "seated7", "--frequencies", "inf"])
        .error_with(&["inf", "not positive and finite"]);
}

#[test]
fn frf_grid_ending_below_its_start() {
    let message = bodyvib(&["frf", "seated7", "--from", "5", "--to", "1"])
        .error_with(&["(1 Hz) below where it starts (5 Hz)"])
        .to_string();
    assert_starts(&message, "seated7: ");
}

#[test]
fn frf_zero_points() {
    bodyvib(&["frf", "seated7", "--points", "0"]).error_with(&["seated7: ", "at least one point"]);
}

#[test]
fn frf_one_point_between_two_frequencies() {
    bodyvib(&["frf", "seated7", "--points", "1"]).error_with(&["seated7: ", "at least two points"]);
}

#[test]
fn frf_model_without_inputs() {
    let text = variant(&[
        ("inputs = [ { name = \"seat\", symbol = \"q0\" } ]\n", ""),
        ("z1 - q0", "z1"),
    ]);
    let dir = Dir::new();
    let path = dir.write("model.toml", &text);
    let p = path.to_str().unwrap();
    bodyvib(&["check", p]).ok();
    let message = bodyvib(&["frf", p]).error_with(&["no inputs"]).to_string();
    assert_starts(&message, &format!("{p}: "));
}

#[test]
fn output_into_a_nonexistent_directory() {
    let dir = Dir::new();
    let out = dir.path().join("nodir").join("out.csv");
    let o = out.to_str().unwrap();
    for args in [
        vec!["frf", "seated7", "--format", "csv", "--output", o],
        vec!["modes", "seated7", "--output", o],
        vec!["show", "seated7", "--output", o],
    ] {
        bodyvib(&args).error_with(&[o, "cannot write"]);
        assert!(!out.exists());
        assert!(dir.listing().is_empty(), "left behind: {:?}", dir.listing());
    }
}

#[test]
fn output_onto_a_directory_leaves_no_partial_file() {
    let dir = Dir::new();
    std::fs::create_dir(dir.path().join("sub")).unwrap();
    let out = dir.path().join("sub");
    let o = out.to_str().unwrap();
    bodyvib(&["frf", "seated7", "--format", "csv", "--output", o]).error_with(&[o, "cannot write"]);
    assert_eq!(dir.listing(), ["sub"], "a temporary file was left behind");
    assert!(std::fs::read_dir(&out).unwrap().next().is_none());
}

#[test]
fn usage_errors_are_one_line_with_status_2() {
    for (args, words) in [
        (
            vec!["frf", "seated7", "--points", "abc"],
            vec!["abc", "--points"],
        ),
        (vec!["frf", "seated7", "--format", "xml"], vec!["xml"]),
        (vec!["frobnicate"], vec!["frobnicate"]),
        (
            vec!["frf", "seated7", "--frequencies", "1", "--from", "2"],
            vec!["--from"],
        ),
    ] {
        let run = bodyvib(&args);
        run.error_with(&words);
        assert_eq!(run.output.status.code(), Some(2), "{args:?}");
    }
}

#[test]
fn help_and_version_succeed() {
    assert!(bodyvib(&["--help"]).ok().contains("frf"));
    assert!(bodyvib(&["frf", "--help"]).ok().contains("--frequencies"));
    assert!(bodyvib(&["--version"]).ok().starts_with("bodyvib "));
}

#[test]
fn an_input_without_name_or_symbol() {
    let text = variant(&[(r#"{ name = "seat", symbol = "q0" }"#, r#"{ unit = "m" }"#)]);
    let (_dir, path, run) = check(&text);
    let message = run.error_with(&["inputs[1]", "needs a `name` or a `symbol`"]);
    assert_starts(message, &at(&path, &text, r#"{ unit = "m" }"#, 0));
}

#[test]
fn frf_unknown_output_lists_the_outputs() {
    let message = bodyvib(&["frf", "seated7", "--outputs", "head_pitch,neck"])
        .error_with(&["no output `neck`", "head_vertical, head_pitch"])
        .to_string();
    assert_starts(&message, "seated7: ");
}

#[test]
fn an_input_may_be_called_all_and_then_input_all_is_that_input() {
    // `--input all` moves every input together only when no input has that
    // name; a model's own name comes first.
    let text = std::fs::read_to_string(concat!(
        env!("CARGO_MANIFEST_DIR"),
        "/../core/models/seated-upright.toml"
    ))
    .unwrap()
    .replace(r#"name = "footrest""#, r#"name = "all""#)
    .replace(
        r#"bodies = ["footrest", "leg"]"#,
        r#"bodies = ["all", "leg"]"#,
    );
    let dir = Dir::new();
    let path = dir.write("upright.toml", &text);
    let path = path.to_str().unwrap();
    let json = |args: &[&str]| bodyvib(args).json();
    let own = json(&["frf", path, "--input", "all", "--format", "json"]);
    let footrest = json(&[
        "frf",
        "seated-upright",
        "--input",
        "footrest",
        "--format",
        "json",
    ]);
    let together = json(&[
        "frf",
        "seated-upright",
        "--input",
        "all",
        "--format",
        "json",
    ]);
    assert_eq!(own["apparent_mass"], footrest["apparent_mass"]);
    assert_ne!(own["apparent_mass"], together["apparent_mass"]);
}

/// An inverted pendulum (a body balanced on a pin, with gravity): its
/// growing pole is called unstable, and `frf` warns that the model has no
/// steady-state response rather than answering as if it had.
#[test]
fn an_unstable_model_is_said_to_be_so() {
    let text = r#"format = "bodyvib-model/1"
gravity = 9.81
inputs = [{ name = "seat" }]
[[bodies]]
name = "bob"
mass = 2.0
inertia = 0.05
at = [0, 0.4]
[[joints]]
bodies = ["ground", "bob"]
at = [0, 0]
constraint = "pin"
[[joints]]
bodies = ["seat", "bob"]
at = [0, 0.4]
z = { stiffness = 1e-9 }
"#;
    let dir = Dir::new();
    let path = dir.write("inverted.toml", text);
    let p = path.to_str().unwrap();
    let modes = bodyvib(&["modes", p]);
    assert!(modes.success(), "{}", modes.stderr);
    assert!(
        modes.stdout.contains("unstable (growing)"),
        "{}",
        modes.stdout
    );
    let json = bodyvib(&["modes", p, "--format", "json"]);
    let v: serde_json::Value = serde_json::from_str(&json.stdout).unwrap();
    let unstable = v["damped_modes"]
        .as_array()
        .unwrap()
        .iter()
        .filter(|m| m["unstable"] == true)
        .count();
    assert_eq!(unstable, 1, "{v}");
    let frf = bodyvib(&["frf", p, "--points", "3"]);
    assert!(frf.success());
    // ω² = −m g L/(I + m L²): the growing pole is its square root (4.606,
    // printed to four significant digits).
    let (m, l, i, g): (f64, f64, f64, f64) = (2.0, 0.4, 0.05, 9.81);
    let pole = (m * g * l / (i + m * l * l)).sqrt();
    assert!(
        frf.stderr.lines().any(|line| line
            == format!(
                "bodyvib: warning: {p} is unstable (a pole at +{pole:.3} 1/s): it has no steady-state response; these are the linear equations' values"
            )),
        "{}",
        frf.stderr
    );
}

#[test]
fn huge_numbers_are_written_short_and_causes_once() {
    // Rust writes 1e300 as a 1 and 300 zeros; messages give it as typed.
    let run = bodyvib(&["frf", "seated7", "--to", "1e300"]);
    let m = run.error_with(&["frequency 1e300 Hz"]);
    assert!(!m.contains("0000000000"), "{m}");
    // A full disk names the file and says why once.
    #[cfg(target_os = "linux")]
    {
        let corpus = concat!(
            env!("CARGO_MANIFEST_DIR"),
            "/../../tests/corpus/records/time-units.csv"
        );
        let run = bodyvib(&["evaluate", corpus, "--export-weighted", "/dev/full"]);
        let m = run.error_with(&["/dev/full: cannot write: "]);
        let why = std::io::Error::from_raw_os_error(28).to_string(); // ENOSPC
        assert_eq!(m.matches(why.as_str()).count(), 1, "{m}");
    }
}

#[test]
fn models_dir_names_a_further_folder_for_attachments() {
    let dir = Dir::new();
    let lib = dir.path().join("lib");
    let own = dir.path().join("own");
    std::fs::create_dir_all(&lib).unwrap();
    std::fs::create_dir_all(&own).unwrap();
    let seated7 = bodyvib_core::presets::preset("seated7").unwrap().text;
    std::fs::write(lib.join("occupant.toml"), seated7).unwrap();
    let seat = own.join("seat.toml");
    std::fs::write(
        &seat,
        "format = \"bodyvib-model/1\"\ninputs = [ { name = \"seat\", symbol = \"q0\" } ]\n\
         [[attach]]\nmodel = \"occupant.toml\"\nprefix = \"o\"\ninputs = { seat = \"q0\" }\n",
    )
    .unwrap();
    let seat = seat.to_str().unwrap();
    // Not in the file's folder: not found there, and no other folder named.
    bodyvib(&["check", seat]).error_with(&["occupant.toml"]);
    let ok = bodyvib(&["check", seat, "--models-dir", lib.to_str().unwrap()]);
    assert!(ok.ok().contains("7 coordinates"), "{}", ok.stdout);
    // A path that leaves the folder says how to allow it.
    let up = own.join("up.toml");
    std::fs::write(
        &up,
        "format = \"bodyvib-model/1\"\ninputs = [ { name = \"seat\", symbol = \"q0\" } ]\n\
         [[attach]]\nmodel = \"../lib/occupant.toml\"\nprefix = \"o\"\ninputs = { seat = \"q0\" }\n",
    )
    .unwrap();
    bodyvib(&["check", up.to_str().unwrap()])
        .error_with(&["is outside the folder", "--models-dir"]);
    let ok = bodyvib(&[
        "modes",
        up.to_str().unwrap(),
        "--models-dir",
        lib.to_str().unwrap(),
    ]);
    assert!(ok.success(), "{}", ok.stderr);
    let missing = dir.path().join("nowhere");
    bodyvib(&["check", seat, "--models-dir", missing.to_str().unwrap()])
        .error_with(&["--models-dir", "no such folder"]);
}
