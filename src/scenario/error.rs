use std::fmt;

/// A scenario file that cannot be used. Displayed as one line naming the file and the key.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub struct ScenarioError {
    pub file: String,
    /// Dotted path of the offending key (`robot[1].role`), or a line/column for syntax errors.
    pub key: String,
    pub message: String,
}

impl fmt::Display for ScenarioError {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        if self.key.is_empty() {
            write!(f, "{}: {}", self.file, self.message)
        } else {
            write!(f, "{}: {}: {}", self.file, self.key, self.message)
        }
    }
}

impl ScenarioError {
    pub fn new(file: &str, key: impl Into<String>, message: impl Into<String>) -> Self {
        ScenarioError {
            file: file.to_string(),
            key: key.into(),
            message: message.into(),
        }
    }

    pub fn io(file: &str, e: &std::io::Error) -> Self {
        ScenarioError::new(file, "", format!("cannot read: {e}"))
    }
}
