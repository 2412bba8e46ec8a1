//! Spec codes as newtypes with named constants, so an unknown code still decodes and prints as
//! its number.

use std::fmt;

use crate::catalogue;

/// An S-57 object class code (FRID OBJL), e.g. [`ObjectClass::DEPARE`] = 42.
#[derive(Debug, Clone, Copy, PartialEq, Eq, PartialOrd, Ord, Hash)]
pub struct ObjectClass(pub u16);

/// An S-57 attribute code (ATTF/NATF ATTL), e.g. [`AttributeCode::DRVAL1`] = 87.
#[derive(Debug, Clone, Copy, PartialEq, Eq, PartialOrd, Ord, Hash)]
pub struct AttributeCode(pub u16);

macro_rules! consts {
    ($ty:ident { $($name:ident = $code:expr, $doc:expr;)* }) => {
        impl $ty {
            $(#[doc = $doc] pub const $name: $ty = $ty($code);)*
        }
    };
}

consts!(ObjectClass {
    BRIDGE = 11, "Bridge.";
    BUAARE = 13, "Built-up area.";
    CBLOHD = 21, "Cable, overhead.";
    CANALS = 23, "Canal.";
    CAUSWY = 26, "Causeway.";
    CTNARE = 27, "Caution area.";
    COALNE = 30, "Coastline.";
    CONVYR = 34, "Conveyor.";
    DAMCON = 38, "Dam.";
    DWRTCL = 40, "Deep water route centreline.";
    DWRTPT = 41, "Deep water route part.";
    DEPARE = 42, "Depth area.";
    DEPCNT = 43, "Depth contour.";
    DOCARE = 45, "Dock area.";
    DRGARE = 46, "Dredged area.";
    DYKCON = 49, "Dyke.";
    FAIRWY = 51, "Fairway.";
    FSHFAC = 55, "Fishing facility.";
    FLODOC = 57, "Floating dock.";
    GATCON = 61, "Gate.";
    HULKES = 65, "Hulk.";
    ICEARE = 66, "Ice area.";
    ISTZNE = 68, "Inshore traffic zone.";
    LAKARE = 69, "Lake.";
    LNDARE = 71, "Land area.";
    MORFAC = 84, "Mooring/warping facility.";
    OBSTRN = 86, "Obstruction.";
    OFSPLF = 87, "Offshore platform.";
    PILPNT = 90, "Pile.";
    PIPOHD = 93, "Pipeline, overhead.";
    PONTON = 95, "Pontoon.";
    PRCARE = 96, "Precautionary area.";
    PYLONS = 98, "Pylon/bridge support.";
    RESARE = 112, "Restricted area.";
    RIVERS = 114, "River.";
    SBDARE = 121, "Seabed area.";
    SLCONS = 122, "Shoreline construction.";
    SOUNDG = 129, "Sounding.";
    TSSLPT = 148, "Traffic separation scheme lane part.";
    UWTROC = 153, "Underwater/awash rock.";
    UNSARE = 154, "Unsurveyed area.";
    WRECKS = 159, "Wreck.";
    M_COVR = 302, "Coverage (meta object).";
    M_QUAL = 308, "Quality of data (meta object).";
});

consts!(AttributeCode {
    CATCOV = 18, "Category of coverage.";
    CATMOR = 40, "Category of mooring/warping facility.";
    CATOBS = 42, "Category of obstruction.";
    CATSLC = 60, "Category of shoreline construction.";
    CATWRK = 71, "Category of wreck.";
    CATZOC = 72, "Category of zone of confidence in data.";
    CONDTN = 81, "Condition.";
    DRVAL1 = 87, "Depth range value 1 (shallowest depth of the area).";
    DRVAL2 = 88, "Depth range value 2 (deepest depth of the area).";
    EXPSOU = 93, "Exposition of sounding.";
    HORCLR = 98, "Horizontal clearance.";
    OBJNAM = 116, "Object name.";
    QUASOU = 125, "Quality of sounding measurement.";
    RESTRN = 131, "Restriction.";
    SCAMIN = 133, "Scale minimum.";
    TECSOU = 156, "Technique of sounding measurement.";
    VALDCO = 174, "Value of depth contour.";
    VALSOU = 179, "Value of sounding.";
    VERCLR = 181, "Vertical clearance.";
    VERCCL = 182, "Vertical clearance, closed.";
    VERCOP = 183, "Vertical clearance, open.";
    VERCSA = 184, "Vertical clearance, safe.";
    WATLEV = 187, "Water level effect.";
    NOBJNM = 301, "Object name in national language.";
});

impl ObjectClass {
    /// The six-character acronym from the object catalogue (e.g. `"DEPARE"`), or `None` for a
    /// code the catalogue does not know.
    pub fn acronym(self) -> Option<&'static str> {
        catalogue::object_class(self).map(|c| c.acronym)
    }

    /// The class for an acronym, if the catalogue knows it.
    pub fn from_acronym(acronym: &str) -> Option<Self> {
        catalogue::object_class_by_acronym(acronym).map(|c| ObjectClass(c.code))
    }
}

impl AttributeCode {
    /// The six-character acronym from the attribute catalogue (e.g. `"DRVAL1"`), or `None`.
    pub fn acronym(self) -> Option<&'static str> {
        catalogue::attribute(self).map(|a| a.acronym)
    }

    /// The attribute code for an acronym, if the catalogue knows it.
    pub fn from_acronym(acronym: &str) -> Option<Self> {
        catalogue::attribute_by_acronym(acronym).map(|a| AttributeCode(a.code))
    }
}

impl fmt::Display for ObjectClass {
    /// The acronym, or the number for a code the catalogue does not know.
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match self.acronym() {
            Some(a) => f.write_str(a),
            None => write!(f, "{}", self.0),
        }
    }
}

impl fmt::Display for AttributeCode {
    /// The acronym, or the number for a code the catalogue does not know.
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match self.acronym() {
            Some(a) => f.write_str(a),
            None => write!(f, "{}", self.0),
        }
    }
}
