//! The pole engine (being written).
