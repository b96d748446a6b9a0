//! An opened FMU: the archive extracted, `modelDescription.xml` read, the library found
//! and its functions resolved. Instances are made from it with [`Fmu::instantiate`].

use crate::archive::{self, Extracted};
use crate::error::FmiError;
use crate::ffi;
use crate::model::{FmiVersion, FmuModel};
use crate::unit::{self, VarMap, fmi2::Fmi2Unit, fmi3::Fmi3Unit, fmi3::Setup};
use mimic_cosim::{ModelDescription, Unit, Value, ValueRef};
use std::path::{Path, PathBuf};
use std::sync::Arc;

/// The platform folder of `binaries/` mimic loads from: FMI 3.0 names it `x86_64-linux`,
/// FMI 2.0 `linux64` (an FMI 2.0 FMU in the 3.0 folder is accepted too).
pub fn platform_folders(version: FmiVersion) -> &'static [&'static str] {
    match version {
        FmiVersion::V3 => &["x86_64-linux"],
        FmiVersion::V2 => &["linux64", "x86_64-linux"],
    }
}

enum Api {
    V2(Arc<ffi::fmi2::Api>),
    V3(Arc<ffi::fmi3::Api>),
}

/// An FMU ready to instantiate.
pub struct Fmu {
    pub extracted: Extracted,
    pub model: FmuModel,
    /// The description mimic shows (dense value references, lanes).
    pub description: ModelDescription,
    map: Vec<VarMap>,
    api: Api,
}

impl Fmu {
    /// Extracts (once, into the cache), reads the model description, loads the Linux
    /// x86_64 library and resolves every function mimic calls.
    pub fn open(path: &Path) -> Result<Fmu, FmiError> {
        let extracted = archive::extract(path)?;
        let model = FmuModel::read(&extracted)?;
        let library = library_path(&extracted, &model)?;
        let cs = &model.cosim;
        let api = match model.version {
            FmiVersion::V3 => Api::V3(Arc::new(
                ffi::fmi3::Api::load(&library, cs.can_get_and_set_state, cs.can_serialize_state && cs.can_get_and_set_state)
                    .map_err(|e| e.in_archive(&extracted.archive, &extracted.dir))?,
            )),
            FmiVersion::V2 => Api::V2(Arc::new(
                ffi::fmi2::Api::load(&library, cs.can_get_and_set_state, cs.can_serialize_state && cs.can_get_and_set_state)
                    .map_err(|e| e.in_archive(&extracted.archive, &extracted.dir))?,
            )),
        };
        let (description, map) = unit::describe(&model);
        Ok(Fmu { extracted, model, description, map, api })
    }

    /// Only reads the archive and its model description (what `mimic describe --fmu` and
    /// `mimic.fmu.inspect` show); loads no code.
    pub fn inspect(path: &Path) -> Result<(FmuModel, ModelDescription), FmiError> {
        let extracted = archive::extract(path)?;
        let model = FmuModel::read(&extracted)?;
        let (description, _) = unit::describe(&model);
        Ok((model, description))
    }

    /// A new instance called `instance_name`; `starts` are set before initialization.
    /// Instantiation itself happens at `enter_initialization` (FMI 3.0 needs the
    /// early-return flag then).
    pub fn instantiate(&self, instance_name: &str, starts: Vec<(ValueRef, Value)>, debug_logging: bool) -> Box<dyn Unit> {
        let resources = self.extracted.file("resources");
        let mut resource_path = resources.display().to_string();
        if !resource_path.ends_with('/') {
            resource_path.push('/');
        }
        // The instance's description shows the start values it really starts from.
        let mut description = self.description.clone();
        for (vr, value) in &starts {
            description.variables[vr.0 as usize].start = Some(value.clone());
        }
        let setup =
            Setup { instance_name: instance_name.to_string(), token: self.model.token.clone(), resource_path, debug_logging, starts };
        match &self.api {
            Api::V3(api) => Box::new(Fmi3Unit::new(description, self.map.clone(), api.clone(), setup)),
            Api::V2(api) => Box::new(Fmi2Unit::new(description, self.map.clone(), api.clone(), setup)),
        }
    }
}

fn library_path(fmu: &Extracted, model: &FmuModel) -> Result<PathBuf, FmiError> {
    let folders = platform_folders(model.version);
    for folder in folders {
        let path = fmu.file(&format!("binaries/{folder}/{}.so", model.cosim.model_identifier));
        if path.is_file() {
            return Ok(path);
        }
    }
    let rel = format!("binaries/{}/{}.so", folders[0], model.cosim.model_identifier);
    let found = fmu.list("binaries");
    Err(FmiError::NoBinary {
        archive: fmu.archive.clone(),
        expected: rel,
        found: if found.is_empty() { "no binaries at all".into() } else { found.join(", ") },
    })
}
