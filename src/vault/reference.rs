//! PROVISIONAL (owned by the body-model helper): the reference vault keyframes and the COM tables of Eq. (4).

use super::VaultError;

/// One keyframe of the reference vault.
#[derive(Clone, Debug, PartialEq)]
pub struct Keyframe {
    pub name: String,
}

/// The reference vault.
#[derive(Clone, Debug, PartialEq, Default)]
pub struct ReferenceVault {
    pub keyframes: Vec<Keyframe>,
}

impl ReferenceVault {
    pub fn parse(_text: &str) -> Result<Self, VaultError> {
        Ok(Self::default())
    }
    pub fn builtin() -> Self {
        Self::default()
    }
}
