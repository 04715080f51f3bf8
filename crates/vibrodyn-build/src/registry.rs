//! The registries of feed models and force elements: a model joins with one registration, and
//! every command that reads a description can then use it.

use crate::{BuildError, Rules, SchemeAdvice};
use std::sync::OnceLock;
use vibrodyn_description::{ElementDescription, FeedDescription};
use vibrodyn_feed::FeedModel;
use vibrodyn_mbs::{BodySpec, ForceElement};

/// What a feed builder sees: the `[[feed]]` table, the mass to build it with (the table's, or an
/// input of the run), gravity, and the rules helper that names its keys (`feed.NAME.KEY`).
#[derive(Debug, Clone, Copy)]
pub struct FeedContext<'a> {
    /// The table as written.
    pub feed: &'a FeedDescription,
    /// The feed mass to build, kg.
    pub mass_kg: f64,
    /// The machine's gravity, m/s^2.
    pub gravity_m_per_s2: [f64; 2],
    /// Errors name `feed.NAME.KEY` of this description.
    pub rules: Rules<'a>,
}

/// Bodies and force elements a feed adds to the machine itself.
#[derive(Debug, Default)]
pub struct MachineParts {
    /// Bodies (on joints to the host or to each other).
    pub bodies: Vec<BodySpec>,
    /// Force elements between them.
    pub elements: Vec<Box<dyn ForceElement>>,
}

/// What a feed builder makes.
#[derive(Debug)]
pub enum BuiltFeed {
    /// The feed is part of the multibody model (an added mass, a sprung absorber): it enters the
    /// mass matrix and appears in every analysis as it is.
    Parts(MachineParts),
    /// The feed has dynamics of its own, coupled through its host ([`vibrodyn_mbs::FedMachine`]).
    /// The linear analyses see it as an added mass on the host that moves with the host normal to
    /// its x axis and freely along it (the paper's limit behind eq. 11).
    Model(Box<dyn FeedModel>),
}

/// Builds one feed model from its `[[feed]]` table (`model = "..."`).
pub trait FeedBuilder: Send + Sync {
    /// The `model` tag it answers to.
    fn model(&self) -> &'static str;

    /// Reads and checks the table's own keys and builds the feed; every error names its key.
    fn build(&self, context: &FeedContext<'_>) -> Result<BuiltFeed, BuildError>;

    /// The scheme this model advises for integrating a machine that carries `feed`, from the
    /// table as written (a key it needs that is missing or wrong leaves the default advice; the
    /// build reports it), or `None` if the feed leaves the machine's own scheme standing (a feed
    /// that only adds rigid parts). Default: [`SchemeAdvice::unmeasured`], the library default,
    /// for a model with dynamics of its own that has measured no scheme.
    fn advised_scheme(&self, feed: &FeedDescription) -> Option<SchemeAdvice> {
        let _ = feed;
        Some(SchemeAdvice::unmeasured(self.model()))
    }
}

/// What a force-element builder sees: the `[[element]]` table and the rules helper that names its
/// keys (`element.NAME.KEY`).
#[derive(Debug, Clone, Copy)]
pub struct ElementContext<'a> {
    /// The table as written.
    pub element: &'a ElementDescription,
    /// Errors name `element.NAME.KEY` of this description.
    pub rules: Rules<'a>,
}

/// Builds one force element from its `[[element]]` table (`model = "..."`).
pub trait ElementBuilder: Send + Sync {
    /// The `model` tag it answers to.
    fn model(&self) -> &'static str;

    /// Reads and checks the table's own keys and builds the element.
    fn build(&self, context: &ElementContext<'_>) -> Result<Box<dyn ForceElement>, BuildError>;
}

/// The feed models and force elements a description may name.
#[derive(Default)]
pub struct Registry {
    feeds: Vec<Box<dyn FeedBuilder>>,
    elements: Vec<Box<dyn ElementBuilder>>,
}

impl std::fmt::Debug for Registry {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.debug_struct("Registry")
            .field("feeds", &self.feed_models())
            .field("elements", &self.element_models())
            .finish()
    }
}

impl Registry {
    /// Every built-in feed model and force element.
    pub fn builtin() -> Self {
        let mut r = Registry::default();
        crate::feeds::register(&mut r);
        crate::elements::register(&mut r);
        r
    }

    /// The built-in registry, made once per process.
    pub fn standard() -> &'static Registry {
        static STANDARD: OnceLock<Registry> = OnceLock::new();
        STANDARD.get_or_init(Registry::builtin)
    }

    /// Adds a feed builder (it replaces one with the same tag).
    pub fn add_feed(&mut self, builder: Box<dyn FeedBuilder>) {
        self.feeds.retain(|b| b.model() != builder.model());
        self.feeds.push(builder);
    }

    /// Adds a force-element builder (it replaces one with the same tag).
    pub fn add_element(&mut self, builder: Box<dyn ElementBuilder>) {
        self.elements.retain(|b| b.model() != builder.model());
        self.elements.push(builder);
    }

    /// The builder of feed model `model`.
    pub fn feed(&self, model: &str) -> Option<&dyn FeedBuilder> {
        self.feeds
            .iter()
            .find(|b| b.model() == model)
            .map(|b| b.as_ref())
    }

    /// The builder of force element `model`.
    pub fn element(&self, model: &str) -> Option<&dyn ElementBuilder> {
        self.elements
            .iter()
            .find(|b| b.model() == model)
            .map(|b| b.as_ref())
    }

    /// The registered feed models' tags.
    pub fn feed_models(&self) -> Vec<&'static str> {
        self.feeds.iter().map(|b| b.model()).collect()
    }

    /// The registered force elements' tags.
    pub fn element_models(&self) -> Vec<&'static str> {
        self.elements.iter().map(|b| b.model()).collect()
    }
}
