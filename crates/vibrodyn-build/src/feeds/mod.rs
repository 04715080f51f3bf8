//! The built-in feed models, one file each: its parameters, their rules and its builder (and,
//! for a model that lives nowhere else, the model itself). A new feed model is one new file here
//! and one line in the list below.

use crate::Registry;

mod bed_geometry;

/// Declares each feed module and registers its builder.
macro_rules! builtin_feeds {
    ($($module:ident => $builder:ident),* $(,)?) => {
        $(mod $module;)*
        /// Adds every built-in feed builder to `registry`.
        pub(crate) fn register(registry: &mut Registry) {
            $(registry.add_feed(Box::new($module::$builder));)*
        }
    };
}

builtin_feeds! {
    added_mass => AddedMass,
    columns => Columns,
    lammps_bed => LammpsBedModel,
    particle_bed => ParticleBed,
    rapier_bed => RapierBed,
    sliding_block => SlidingBlock,
}
