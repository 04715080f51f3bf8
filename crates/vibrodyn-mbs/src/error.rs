//! Errors of building a model and of running it.

/// A model that cannot be compiled: the key (body, joint, element name) and the rule broken.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum ModelError {
    /// A name refers to a body that does not exist.
    #[error("{what} `{owner}` refers to unknown body `{name}`")]
    UnknownBody {
        /// What refers (e.g. "joint of body", "spring").
        what: String,
        /// Its name.
        owner: String,
        /// The unknown name.
        name: String,
    },
    /// A name refers to a coordinate that does not exist.
    #[error("{what} `{owner}` refers to unknown coordinate `{name}` (known: {known})")]
    UnknownCoordinate {
        /// What refers.
        what: String,
        /// Its name.
        owner: String,
        /// The unknown name.
        name: String,
        /// The known coordinate names.
        known: String,
    },
    /// A value breaks a rule.
    #[error("`{key}`: {rule}")]
    Invalid {
        /// The key, e.g. `body[frame].inertia_kg_m2`.
        key: String,
        /// The rule, with the value found.
        rule: String,
    },
    /// The joints do not form a tree rooted at the ground.
    #[error("the joints do not form a tree: body `{body}` is its own ancestor (a loop)")]
    Loop {
        /// A body on the loop.
        body: String,
    },
    /// Two parts have the same name.
    #[error("{what} name `{name}` is used twice")]
    Duplicate {
        /// What kind of part.
        what: String,
        /// The name.
        name: String,
    },
}

/// A simulation that cannot go on.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum SimulationError {
    /// The mass matrix is not positive definite at this configuration.
    #[error("the mass matrix is not positive definite at t = {t_s} s (a coordinate without inertia, e.g. a massless body on its own joint)")]
    SingularMass {
        /// Time, s.
        t_s: f64,
    },
    /// The static equilibrium search did not converge.
    #[error("static equilibrium not found after {iterations} Newton iterations (residual {residual:.3e} N): {hint}")]
    NoEquilibrium {
        /// Iterations spent.
        iterations: usize,
        /// Largest generalized force left.
        residual: f64,
        /// What to try.
        hint: String,
    },
}
