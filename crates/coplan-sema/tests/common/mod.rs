//! A fixture catalogue of the three shipped cells as tasks/README.md
//! describes them ("Notes for the cells"), so that the semantic tests do not
//! depend on the world crate.

#![allow(dead_code)]

use std::path::PathBuf;

use coplan_sema::{EnvObject, Environment, NamedFrame};
use nalgebra::{Isometry3, Translation3, UnitQuaternion};

fn object(name: &str, frames: &[(&str, [f64; 3])]) -> EnvObject {
    EnvObject {
        name: name.into(),
        frames: frames
            .iter()
            .map(|(n, t)| NamedFrame {
                name: (*n).into(),
                object_from_frame: Isometry3::from_parts(
                    Translation3::new(t[0], t[1], t[2]),
                    UnitQuaternion::identity(),
                ),
            })
            .collect(),
        world_from_object: None,
    }
}

/// The catalogue for an ENVIRONMENT name (None for unknown names).
pub fn environment(name: &str) -> Option<Environment> {
    let mut objects = vec![
        object("Bolzen", &[]),
        object("Passung", &[]),
        object("Werkstück", &[("Blickpunkt", [0.0, 0.0, 0.05])]),
        object("Glasplatte", &[]),
        object("Feder", &[]),
        object("Peilstab", &[]),
        object("Stange", &[]),
        object("Platte", &[]),
        object("Objekt", &[]),
    ];
    let mut obstacles = Vec::new();
    match name {
        "Zwei_Pumas" => {}
        "Zwei_Pumas_mit_Tisch" => {
            obstacles.push(object("Tisch", &[("Tischkante", [0.0, 0.4, 0.8])]));
            objects.push(object("Stab", &[]));
            objects.push(object("Block", &[]));
        }
        "Zwei_Pumas_mit_Tisch_und_Kiste" => {
            obstacles.push(object("Tisch", &[("Tischkante", [0.0, 0.4, 0.8])]));
            obstacles.push(object("Kiste", &[]));
            objects.push(object("Block", &[]));
        }
        _ => return None,
    }
    for o in &mut obstacles {
        o.world_from_object = Some(Isometry3::translation(0.0, 0.35, 0.0));
    }
    Some(Environment {
        name: name.into(),
        manipulators: vec!["Puma_1".into(), "Puma_2".into()],
        objects,
        obstacles,
    })
}

/// `tasks/` of the repository.
pub fn tasks_dir() -> PathBuf {
    PathBuf::from(env!("CARGO_MANIFEST_DIR")).join("../../tasks")
}

/// Parses and analyses a text against the fixture catalogue.
pub fn check(
    text: &str,
) -> (
    coplan_sema::TaskIr,
    Vec<coplan_diagnostics::Diagnostic>,
    Vec<coplan_diagnostics::Diagnostic>,
) {
    let parse = coplan_syntax::parse(text);
    let env = parse
        .ast
        .environment
        .as_ref()
        .and_then(|e| environment(&e.text));
    let (ir, diags) = coplan_sema::analyze(&parse.ast, env.as_ref());
    (ir, parse.diagnostics, diags)
}
