//! Species (named materials) and the symmetric pair table that holds the contact parameters of
//! every pair of species, kept apart from the laws (as in MercuryDPM).

use serde::{Deserialize, Serialize};

use crate::contact::ContactParameters;
use crate::TableError;

/// Index of a species inside one [`ContactTable`] (cheap to copy, store one per body/layer).
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash, PartialOrd, Ord)]
pub struct SpeciesId(u16);

impl SpeciesId {
    /// Position of the species in its table.
    pub fn index(self) -> usize {
        self.0 as usize
    }
}

/// A named material.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Species {
    /// Unique name, e.g. `"steel"`, `"grain"` (key `name`).
    pub name: String,
    /// Optional density \[kg/m³\] (key `density_kg_per_m3`), informative for feed models.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub density_kg_per_m3: Option<f64>,
}

impl Species {
    /// A species with just a name.
    pub fn named(name: impl Into<String>) -> Self {
        Self {
            name: name.into(),
            density_kg_per_m3: None,
        }
    }
}

/// Configuration of one pair entry of a [`ContactTableConfig`].
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct PairConfig {
    /// The two species names (order irrelevant; may be equal).
    pub species: [String; 2],
    /// Contact parameters of the pair (`normal`, `tangential` tables).
    #[serde(flatten)]
    pub parameters: ContactParameters,
}

/// Deserialisable species table:
///
/// ```toml
/// [[species]]
/// name = "tray"
/// [[species]]
/// name = "grain"
///
/// [[pair]]
/// species = ["tray", "grain"]
/// normal = { law = "hertz_stajerman", stiffness_n_per_m_pow_p = 1e6, exponent_p = 1.5, restitution = 0.13 }
/// tangential = { law = "regularised_coulomb", friction_coefficient = 0.4, regularisation_velocity_m_per_s = 1e-3 }
/// ```
#[derive(Debug, Clone, PartialEq, Default, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct ContactTableConfig {
    /// Species, in id order.
    #[serde(default)]
    pub species: Vec<Species>,
    /// Pair entries (key `pair`).
    #[serde(default, rename = "pair")]
    pub pairs: Vec<PairConfig>,
}

/// Species plus a symmetric table of [`ContactParameters`] per unordered pair, with O(1) lookup.
#[derive(Debug, Clone, Default, PartialEq)]
pub struct ContactTable {
    species: Vec<Species>,
    /// Packed lower triangle: entry (i, j), i ≤ j, at `j (j + 1) / 2 + i`.
    pairs: Vec<Option<ContactParameters>>,
}

fn tri(a: SpeciesId, b: SpeciesId) -> usize {
    let (i, j) = if a.0 <= b.0 { (a.0, b.0) } else { (b.0, a.0) };
    let (i, j) = (i as usize, j as usize);
    j * (j + 1) / 2 + i
}

impl ContactTable {
    /// Empty table.
    pub fn new() -> Self {
        Self::default()
    }

    /// Number of species.
    pub fn len(&self) -> usize {
        self.species.len()
    }

    /// True when no species are defined.
    pub fn is_empty(&self) -> bool {
        self.species.is_empty()
    }

    /// Add a species; names must be unique and non-empty.
    pub fn add_species(&mut self, species: Species) -> Result<SpeciesId, TableError> {
        if species.name.is_empty() {
            return Err(TableError::EmptySpeciesName);
        }
        if self.species_id(&species.name).is_some() {
            return Err(TableError::DuplicateSpecies(species.name));
        }
        let max = u16::MAX as usize;
        if self.species.len() >= max {
            return Err(TableError::TooManySpecies { max });
        }
        let id = SpeciesId(self.species.len() as u16);
        self.species.push(species);
        self.pairs.resize(tri(id, id) + 1, None);
        Ok(id)
    }

    /// Id of the species called `name`.
    pub fn species_id(&self, name: &str) -> Option<SpeciesId> {
        self.species
            .iter()
            .position(|s| s.name == name)
            .map(|i| SpeciesId(i as u16))
    }

    /// The species with id `id`.
    pub fn species(&self, id: SpeciesId) -> Result<&Species, TableError> {
        self.species
            .get(id.index())
            .ok_or(TableError::UnknownSpeciesId(id.index()))
    }

    /// All species in id order.
    pub fn all_species(&self) -> &[Species] {
        &self.species
    }

    /// Set (or replace) the parameters of the unordered pair (a, b), after validating them.
    pub fn set_pair(
        &mut self,
        a: SpeciesId,
        b: SpeciesId,
        parameters: ContactParameters,
    ) -> Result<(), TableError> {
        let (na, nb) = (self.species(a)?.name.clone(), self.species(b)?.name.clone());
        parameters
            .validate()
            .map_err(|source| TableError::InvalidPair {
                a: na,
                b: nb,
                source,
            })?;
        self.pairs[tri(a, b)] = Some(parameters);
        Ok(())
    }

    /// Parameters of the pair (a, b) = (b, a); error if the pair was never set.
    #[inline]
    pub fn get(&self, a: SpeciesId, b: SpeciesId) -> Result<&ContactParameters, TableError> {
        match self.pairs.get(tri(a, b)) {
            Some(Some(p)) => Ok(p),
            Some(None) => Err(TableError::MissingPair {
                a: self.species(a)?.name.clone(),
                b: self.species(b)?.name.clone(),
            }),
            None => {
                let bad = if self.species(a).is_err() { a } else { b };
                Err(TableError::UnknownSpeciesId(bad.index()))
            }
        }
    }

    /// Parameters of the pair named (a, b).
    pub fn get_by_name(&self, a: &str, b: &str) -> Result<&ContactParameters, TableError> {
        let ia = self
            .species_id(a)
            .ok_or_else(|| TableError::UnknownSpecies(a.to_owned()))?;
        let ib = self
            .species_id(b)
            .ok_or_else(|| TableError::UnknownSpecies(b.to_owned()))?;
        self.get(ia, ib)
    }

    /// Error naming the first pair that has no parameters (if any).
    pub fn check_complete(&self) -> Result<(), TableError> {
        for j in 0..self.species.len() {
            for i in 0..=j {
                let (a, b) = (SpeciesId(i as u16), SpeciesId(j as u16));
                self.get(a, b)?;
            }
        }
        Ok(())
    }

    /// Build from configuration: species unique, every pair entry names known species, no pair
    /// twice, all parameters valid. Pairs that are not listed stay missing (lookup errors);
    /// call [`Self::check_complete`] to require all of them.
    pub fn from_config(config: ContactTableConfig) -> Result<Self, TableError> {
        let mut table = Self::new();
        for s in config.species {
            table.add_species(s)?;
        }
        for pair in config.pairs {
            let [na, nb] = pair.species;
            let a = table
                .species_id(&na)
                .ok_or_else(|| TableError::UnknownSpecies(na.clone()))?;
            let b = table
                .species_id(&nb)
                .ok_or_else(|| TableError::UnknownSpecies(nb.clone()))?;
            if table.pairs[tri(a, b)].is_some() {
                return Err(TableError::DuplicatePair { a: na, b: nb });
            }
            table.set_pair(a, b, pair.parameters)?;
        }
        Ok(table)
    }
}
