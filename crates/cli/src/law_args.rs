//! Contact-law and friction options shared by the subcommands.

use anyhow::{bail, Result};
use clap::{Args, ValueEnum};
use stancelab_core::laws::{
    Friction, HyperelasticColumn, LinearSpringDamper, NeptunePowerLaw, NormalLaw, PolynomialTissue,
};

/// Normal-force law, as named on the command line.
#[derive(Clone, Copy, Debug, PartialEq, Eq, ValueEnum)]
pub enum LawName {
    /// Linear spring-damper F = k d A (1 + c d_dot) (seed 000 eq. 1; OpenSim's ElasticFoundationForce).
    Dem,
    /// Neptune power law (seed 004 eq. 3-4, Table II defaults).
    Neptune,
    /// Hyperelastic soft-tissue column (seed 001 strain energy, confined compression).
    Hyperelastic,
}

/// Friction law, as named on the command line.
#[derive(Clone, Copy, Debug, PartialEq, Eq, ValueEnum)]
pub enum FrictionName {
    /// No tangential force.
    None,
    /// Simbody's Stribeck/Hollars law (as OpenSim's ElasticFoundationForce).
    Stribeck,
    /// Seed 004 eq. 5 (viscous capped at Coulomb).
    Neptune,
}

/// Tissue coefficient sets for the hyperelastic column.
#[derive(Clone, Copy, Debug, PartialEq, Eq, ValueEnum)]
pub enum TissueName {
    /// Cheung et al. 2005 (the source seed 001 cites).
    Cheung2005,
    /// Seed 001 as printed (rejected: unstable in compression).
    Seed001,
}

/// Options that choose and parameterise the contact law.
#[derive(Args, Clone, Debug)]
pub struct LawArgs {
    /// Normal-force law.
    #[arg(long, value_enum, default_value = "dem")]
    pub law: LawName,
    /// Stiffness per unit area k, Pa/m (N/m^3), for --law dem.
    #[arg(long, default_value_t = 2.0e7, value_parser = crate::finite_f64)]
    pub stiffness: f64,
    /// Dissipation c, s/m, for --law dem and hyperelastic.
    #[arg(long, default_value_t = 0.0, value_parser = crate::finite_f64)]
    pub dissipation: f64,
    /// Neptune c1 (N/m^c2); Table II prints "60,00,000", read as 6,000,000.
    #[arg(long, default_value_t = 6.0e6, value_parser = crate::finite_f64)]
    pub c1: f64,
    /// Neptune c2.
    #[arg(long, default_value_t = 2.2, value_parser = crate::finite_f64)]
    pub c2: f64,
    /// Neptune c3 (<= 0).
    #[arg(long, default_value_t = -16000.0, allow_negative_numbers = true, value_parser = crate::finite_f64)]
    pub c3: f64,
    /// Neptune c4.
    #[arg(long, default_value_t = 0.8, value_parser = crate::finite_f64)]
    pub c4: f64,
    /// Neptune c5.
    #[arg(long, default_value_t = 1.5, value_parser = crate::finite_f64)]
    pub c5: f64,
    /// Tissue coefficients for --law hyperelastic.
    #[arg(long, value_enum, default_value = "cheung2005")]
    pub tissue: TissueName,
    /// Uniform soft-tissue thickness, m, for --law hyperelastic on an imported mesh.
    #[arg(long, default_value_t = 0.015, value_parser = crate::finite_f64)]
    pub thickness: f64,
    /// Friction law.
    #[arg(long, value_enum, default_value = "none")]
    pub friction: FrictionName,
    /// Static friction coefficient (stribeck).
    #[arg(long, default_value_t = 0.8, value_parser = crate::finite_f64)]
    pub static_friction: f64,
    /// Dynamic friction coefficient (stribeck).
    #[arg(long, default_value_t = 0.6, value_parser = crate::finite_f64)]
    pub dynamic_friction: f64,
    /// Viscous friction coefficient, s/m (stribeck).
    #[arg(long, default_value_t = 0.0, value_parser = crate::finite_f64)]
    pub viscous_friction: f64,
    /// Transition velocity, m/s (stribeck).
    #[arg(long, default_value_t = 0.01, value_parser = crate::finite_f64)]
    pub transition_velocity: f64,
}

impl LawArgs {
    /// The normal law these options describe.
    pub fn normal_law(&self) -> Result<NormalLaw> {
        Ok(match self.law {
            LawName::Dem => NormalLaw::Linear(LinearSpringDamper {
                stiffness_pa_per_m: self.stiffness,
                dissipation_s_per_m: self.dissipation,
            }),
            LawName::Neptune => NormalLaw::Neptune(NeptunePowerLaw {
                c1: self.c1,
                c2: self.c2,
                c3: self.c3,
                c4: self.c4,
                c5: self.c5,
                ..NeptunePowerLaw::default()
            }),
            LawName::Hyperelastic => {
                let tissue = match self.tissue {
                    TissueName::Cheung2005 => PolynomialTissue::cheung_2005(),
                    TissueName::Seed001 => PolynomialTissue::seed_001_as_printed(),
                };
                NormalLaw::Hyperelastic(HyperelasticColumn::new(tissue, self.dissipation)?)
            }
        })
    }

    /// The friction law these options describe.
    pub fn friction_law(&self) -> Result<Friction> {
        let f = match self.friction {
            FrictionName::None => Friction::None,
            FrictionName::Stribeck => Friction::stribeck(
                self.static_friction,
                self.dynamic_friction,
                self.viscous_friction,
                self.transition_velocity,
            ),
            FrictionName::Neptune => Friction::neptune_table_ii(),
        };
        f.validate()?;
        Ok(f)
    }

    /// Uniform tissue thickness, checked.
    pub fn thickness_m(&self) -> Result<f64> {
        if !(self.thickness.is_finite() && self.thickness > 0.0) {
            bail!(
                "--thickness {} is not a positive length in metres (e.g. 0.015)",
                self.thickness
            );
        }
        Ok(self.thickness)
    }
}
