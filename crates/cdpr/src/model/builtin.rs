//! The built-in robots of SPEC §2, embedded in the binary.

use super::Robot;
use crate::ModelError;

const BUILTINS: [(&str, &str); 4] = [
    ("tho8", include_str!("builtin/tho8.toml")),
    ("large16", include_str!("builtin/large16.toml")),
    ("planar4", include_str!("builtin/planar4.toml")),
    ("camera4", include_str!("builtin/camera4.toml")),
];

/// Names of the built-in robots.
pub fn builtin_names() -> Vec<&'static str> {
    BUILTINS.iter().map(|(n, _)| *n).collect()
}

/// A built-in robot by name, or `None`.
pub fn builtin(name: &str) -> Option<Robot> {
    let (_, text) = BUILTINS.iter().find(|(n, _)| *n == name)?;
    Some(Robot::from_toml(text, name).expect("built-in robots are valid (tested)"))
}

/// A built-in robot name or a path to a `.toml` robot file.
pub fn load_robot(name_or_path: &str) -> Result<Robot, ModelError> {
    if let Some(robot) = builtin(name_or_path) {
        return Ok(robot);
    }
    let path = std::path::Path::new(name_or_path);
    if !path.exists() {
        return Err(ModelError::UnknownRobot {
            name: crate::error::clip(name_or_path).into_owned(),
            builtins: builtin_names().join(", "),
        });
    }
    let text = std::fs::read_to_string(path).map_err(|e| ModelError::Io {
        file: name_or_path.to_string(),
        reason: e.to_string(),
    })?;
    Robot::from_toml(&text, name_or_path)
}
