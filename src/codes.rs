//! The registry of what the core tells besides its numbers: why a line was not used
//! ([`Reason`]), what is worth noting about a log ([`Note`]), and the warnings of a fit, an
//! identification or a filter ([`Warning`], its kinds [`WarningCode`]). Every kind has a stable
//! snake_case code, what JSON and the page match on (never the English text), and a message for
//! people. Add a kind here, with a doc comment saying when it is raised.

use std::fmt;

use serde::Serialize;

use crate::model::ModelKind;

/// Why a line (or a sentence) was not used. Rejected reasons are errors in the input;
/// the others are valid input this program has no use for.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash, PartialOrd, Ord)]
pub enum Reason {
    Overlong,
    NoSentence,
    BadChecksum,
    NonAscii,
    BadAddress,
    Malformed,
    Comment,
    UnusedType,
    BeforeFirstEpoch,
    DuplicateInEpoch,
    // reader (issue 10): sentences whose quality or mode says the position is not a measured fix.
    /// GGA quality 6 or mode `E` (dead reckoning) without `include_estimated`.
    EstimatedFix,
    /// GGA quality 7 or mode `M`: a position typed in by hand.
    ManualFix,
    /// GGA quality 8 or mode `S`: a simulator's position.
    SimulatedFix,
    /// Mode `N` (data not valid) on a sentence that would otherwise give a position or a
    /// velocity (RMC/GLL status `A`, VTG with a speed).
    ModeNotValid,
    // truth (issue 12): lines of a truth file in RTKLIB .pos or CSV form (an NMEA truth has the
    // reasons above).
    /// A header or comment line of a truth file (`%` lines of a .pos, the CSV's header).
    TruthHeader,
    /// A truth line with fewer fields than its header's columns.
    TruthBadColumns,
    /// A truth line whose time does not parse (.pos `YYYY/MM/DD HH:MM:SS.S` or GPS week and
    /// seconds; CSV ISO 8601).
    TruthBadTime,
    /// A truth line whose position does not parse or is out of range.
    TruthBadPosition,
}

impl Reason {
    pub const ALL: [Reason; 18] = [
        Reason::Overlong,
        Reason::NoSentence,
        Reason::BadChecksum,
        Reason::NonAscii,
        Reason::BadAddress,
        Reason::Malformed,
        Reason::Comment,
        Reason::UnusedType,
        Reason::BeforeFirstEpoch,
        Reason::DuplicateInEpoch,
        Reason::EstimatedFix,
        Reason::ManualFix,
        Reason::SimulatedFix,
        Reason::ModeNotValid,
        // truth
        Reason::TruthHeader,
        Reason::TruthBadColumns,
        Reason::TruthBadTime,
        Reason::TruthBadPosition,
    ];

    /// The stable code: the key of the `rejected` / `not_used` maps and a diagnostic's `reason`.
    pub fn code(self) -> &'static str {
        match self {
            Reason::Overlong => "overlong",
            Reason::NoSentence => "no_sentence",
            Reason::BadChecksum => "bad_checksum",
            Reason::NonAscii => "non_ascii",
            Reason::BadAddress => "bad_address",
            Reason::Malformed => "malformed",
            Reason::Comment => "comment",
            Reason::UnusedType => "unused_type",
            Reason::BeforeFirstEpoch => "before_first_epoch",
            Reason::DuplicateInEpoch => "duplicate_in_epoch",
            Reason::EstimatedFix => "estimated_fix",
            Reason::ManualFix => "manual_fix",
            Reason::SimulatedFix => "simulated_fix",
            Reason::ModeNotValid => "mode_not_valid",
            Reason::TruthHeader => "truth_header",
            Reason::TruthBadColumns => "truth_bad_columns",
            Reason::TruthBadTime => "truth_bad_time",
            Reason::TruthBadPosition => "truth_bad_position",
        }
    }

    /// True for input errors, false for valid lines that are not used.
    pub fn is_rejection(self) -> bool {
        matches!(
            self,
            Reason::Overlong
                | Reason::NoSentence
                | Reason::BadChecksum
                | Reason::NonAscii
                | Reason::BadAddress
                | Reason::Malformed
                | Reason::TruthBadColumns
                | Reason::TruthBadTime
                | Reason::TruthBadPosition
        )
    }

    pub fn message(self) -> &'static str {
        match self {
            Reason::Overlong => "line longer than 1024 bytes (binary data or lines run together)",
            Reason::NoSentence => "no '$' in the line: not an NMEA sentence (binary data, garbage or another format)",
            Reason::BadChecksum => "checksum after '*' missing, not hexadecimal or not matching the sentence",
            Reason::NonAscii => "sentence contains bytes outside printable ASCII",
            Reason::BadAddress => "sentence address (talker + type) shorter than 3 characters or not upper-case letters and digits",
            Reason::Malformed => "a field needed (time, latitude, longitude, date, speed …) does not parse",
            Reason::Comment => "comment line starting with '#'",
            Reason::UnusedType => "valid sentence of a type not used (text, proprietary …)",
            Reason::BeforeFirstEpoch => "sentence without time before the first time-stamped sentence",
            Reason::DuplicateInEpoch => "second sentence of the same type in one epoch (e.g. GP after GN): the first is kept",
            Reason::EstimatedFix => "estimated (dead-reckoning) position, GGA quality 6 or mode E: left out (include it with --include-estimated)",
            Reason::ManualFix => "position entered by hand, GGA quality 7 or mode M: not a fix",
            Reason::SimulatedFix => "simulated position, GGA quality 8 or mode S (simulator mode): not a fix",
            Reason::ModeNotValid => "mode N (data not valid) on a sentence that would otherwise give a position or a velocity: not used",
            Reason::TruthHeader => "header or comment line of the truth file ('%' lines of a .pos, the CSV's header)",
            Reason::TruthBadColumns => "truth line with fewer fields than the header's columns",
            Reason::TruthBadTime => "truth line whose time does not parse (.pos: YYYY/MM/DD HH:MM:SS or GPS week and seconds; CSV: ISO 8601 UTC)",
            Reason::TruthBadPosition => "truth line whose position (latitude, longitude, height or ECEF x, y, z) does not parse or is out of range",
        }
    }

    pub(crate) fn index(self) -> usize {
        self as usize
    }
}

impl fmt::Display for Reason {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        f.write_str(self.code())
    }
}

/// Things worth telling that are not lost lines.
#[derive(Clone, Copy, Debug, PartialEq, Eq, PartialOrd, Ord)]
pub enum Note {
    MissingChecksum,
    ChecksumIgnored,
    TimeBackwards,
    Gap,
    DateDisagrees,
    NoHeight,
    // reader (issue 10)
    /// A used sentence gave a speed but no course: kept as a speed, no north/east velocity.
    SpeedWithoutCourse,
    /// Heights above mean sea level (GGA/GNS without geoid separation), not ellipsoidal.
    HeightAboveMsl,
    /// The log mixes ellipsoidal and above-MSL heights: the minority kind's heights are dropped
    /// from the Up axis.
    HeightKindDropped,
    /// GLL sentences on a time lattice of their own, apart from GGA/RMC/GNS: set aside.
    GllSetAside,
    /// The input has no line at all.
    EmptyInput,
    /// A user reference (ellipsoidal height) against above-MSL heights.
    UserReferenceAgainstMsl,
    // truth (issue 12): about the truth file and its alignment to the log.
    /// The truth has no dates (NMEA without RMC/ZDA that passed): it takes the log's date.
    TruthDateFromLog,
    /// The log has no date: the truth is matched by time of day, its dates are not used.
    TruthDateNotUsed,
    /// The .pos times are GPS time: converted to UTC with the leap seconds of their date.
    TruthGpstToUtc,
    /// A truth epoch not after the previous one: left out.
    TruthTimeBackwards,
    /// A truth epoch without a height (RMC/GLL only): left out.
    TruthNoHeight,
}

impl Note {
    pub const ALL: [Note; 17] = [
        Note::MissingChecksum,
        Note::ChecksumIgnored,
        Note::TimeBackwards,
        Note::Gap,
        Note::DateDisagrees,
        Note::NoHeight,
        Note::SpeedWithoutCourse,
        Note::HeightAboveMsl,
        Note::HeightKindDropped,
        Note::GllSetAside,
        Note::EmptyInput,
        Note::UserReferenceAgainstMsl,
        // truth
        Note::TruthDateFromLog,
        Note::TruthDateNotUsed,
        Note::TruthGpstToUtc,
        Note::TruthTimeBackwards,
        Note::TruthNoHeight,
    ];
    /// The stable code: a diagnostic's `reason`.
    pub fn code(self) -> &'static str {
        match self {
            Note::MissingChecksum => "missing_checksum",
            Note::ChecksumIgnored => "checksum_ignored",
            Note::TimeBackwards => "time_backwards",
            Note::Gap => "gap",
            Note::DateDisagrees => "date_disagrees",
            Note::NoHeight => "no_height",
            Note::SpeedWithoutCourse => "speed_without_course",
            Note::HeightAboveMsl => "height_above_msl",
            Note::HeightKindDropped => "height_kind_dropped",
            Note::GllSetAside => "gll_set_aside",
            Note::EmptyInput => "empty_input",
            Note::UserReferenceAgainstMsl => "user_reference_against_msl",
            Note::TruthDateFromLog => "truth_date_from_log",
            Note::TruthDateNotUsed => "truth_date_not_used",
            Note::TruthGpstToUtc => "truth_gpst_to_utc",
            Note::TruthTimeBackwards => "truth_time_backwards",
            Note::TruthNoHeight => "truth_no_height",
        }
    }
    pub fn message(self) -> &'static str {
        match self {
            Note::MissingChecksum => "sentence without checksum: accepted",
            Note::ChecksumIgnored => "checksum wrong but accepted because checksums are ignored",
            Note::TimeBackwards => "time went backwards from the previous epoch",
            Note::Gap => "gap: more than 1.5 sample intervals since the previous epoch",
            Note::DateDisagrees => "date differs from the log's (receiver default date before a fix, or a date jump): time placed on the log's time line",
            Note::NoHeight => "fixed epoch without height (RMC/GLL only): not used for the up axis",
            Note::SpeedWithoutCourse => "speed given without a course: kept as a speed (speed_mps), not as north/east velocity",
            Note::HeightAboveMsl => "altitude above mean sea level (no geoid separation in the sentence), not an ellipsoidal height",
            Note::HeightKindDropped => "the log mixes ellipsoidal and above-MSL heights: these epochs' heights are of the minority kind and left out of the up axis",
            Note::GllSetAside => "GLL time stamps never match the GGA/RMC/GNS ones (a lattice of their own): GLL epochs set aside",
            Note::EmptyInput => "the input is empty: no line to read",
            Note::UserReferenceAgainstMsl => "the user reference's height is ellipsoidal but the log's heights are above mean sea level: the up errors include the geoid separation",
            Note::TruthDateFromLog => "the truth has no dates (no RMC or ZDA that passed): its times of day take the log's date",
            Note::TruthDateNotUsed => "the log has no date: the truth is matched by time of day, its dates are not used",
            Note::TruthGpstToUtc => "the truth's times are GPS time: converted to UTC with the leap seconds of their date",
            Note::TruthTimeBackwards => "truth epoch not after the previous one: left out",
            Note::TruthNoHeight => "truth epoch without a height: left out (the errors need the truth in three dimensions)",
        }
    }
}

// reader (issue 10)
/// What kind of position a sentence reports, from GGA's quality or the mode indicator of
/// RMC/GLL/VTG/GNS (NMEA 2.3) or PUBX,00's navStat; `fix_kinds` in the summary counts the fixed
/// epochs by it. Only the first six are fixes; `estimated` is one with `include_estimated`.
#[derive(Clone, Copy, Debug, PartialEq, Eq, PartialOrd, Ord, Serialize)]
#[serde(rename_all = "snake_case")]
pub enum FixKind {
    /// GGA 1, mode `A`: autonomous GNSS.
    Gps,
    /// GGA 2, mode `D`: differential (DGPS, SBAS).
    Dgps,
    /// GGA 3, mode `P`: precise (PPS, P code).
    Pps,
    /// GGA 4, mode `R`: RTK with fixed integers.
    RtkFixed,
    /// GGA 5, mode `F`: RTK with float ambiguities.
    RtkFloat,
    /// GGA 9 or more: a receiver-specific kind of fix.
    Other,
    /// GGA 6, mode `E`, navStat `DR`: dead reckoning.
    Estimated,
    /// GGA 7, mode `M`: entered by hand.
    Manual,
    /// GGA 8, mode `S`: a simulator.
    Simulator,
    /// Mode `N`: not valid.
    NotValid,
}

impl FixKind {
    /// GGA's quality field (0 is no fix: `None`).
    pub fn from_quality(q: u8) -> Option<FixKind> {
        Some(match q {
            0 => return None,
            1 => FixKind::Gps,
            2 => FixKind::Dgps,
            3 => FixKind::Pps,
            4 => FixKind::RtkFixed,
            5 => FixKind::RtkFloat,
            6 => FixKind::Estimated,
            7 => FixKind::Manual,
            8 => FixKind::Simulator,
            _ => FixKind::Other,
        })
    }
    /// A mode indicator letter; `None` for an unknown letter (the status decides alone).
    pub fn from_mode(c: u8) -> Option<FixKind> {
        Some(match c {
            b'A' => FixKind::Gps,
            b'D' => FixKind::Dgps,
            b'P' => FixKind::Pps,
            b'R' => FixKind::RtkFixed,
            b'F' => FixKind::RtkFloat,
            b'E' => FixKind::Estimated,
            b'M' => FixKind::Manual,
            b'S' => FixKind::Simulator,
            b'N' => FixKind::NotValid,
            _ => return None,
        })
    }
    /// Why a sentence of this kind gives no fix (`None`: it is one); `estimated` is one only
    /// when `include_estimated`.
    pub fn not_a_fix(self, include_estimated: bool) -> Option<Reason> {
        match self {
            FixKind::Estimated if !include_estimated => Some(Reason::EstimatedFix),
            FixKind::Manual => Some(Reason::ManualFix),
            FixKind::Simulator => Some(Reason::SimulatedFix),
            FixKind::NotValid => Some(Reason::ModeNotValid),
            _ => None,
        }
    }
}

/// The kinds of warnings, each with its stable code (`code` in JSON). A warning is raised where
/// a result cannot be trusted as it stands, or where something was substituted.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash, PartialOrd, Ord, Serialize)]
#[serde(rename_all = "snake_case")]
pub enum WarningCode {
    // The fit of one series (`fit::fit_bins`).
    /// `dt_model_s` is not a positive number of seconds: the series' interval is used instead.
    DtModelInvalid,
    /// Fewer than 6 log bins in the spectrum: nothing is fitted (too short a record, or too few
    /// samples per segment).
    TooFewBins,
    /// The least-squares search of the first- or second-order fit (`model`) did not converge.
    NoConvergence,
    /// First order: no fit at all (the search found no finite solution).
    NoFit,
    /// First order: β left the band below (under a tenth of the lowest frequency fitted) and
    /// is held there: the spectrum does not flatten, only 2σ²β is determined.
    BetaAtLowerBound,
    /// First order: β left the band above (over ten times Nyquist) and is held there: the
    /// spectrum is flat, white noise.
    BetaAtUpperBound,
    /// First order: β above half the Nyquist frequency: no correlated component is resolved.
    BetaNearNyquist,
    /// First order: β below twice the lowest frequency fitted: the flat part of the spectrum
    /// below β is hardly seen, so β rests on the segment length.
    PlateauNotSeen,
    /// First order: the time constant 1/β exceeds a tenth of the record: β is poorly
    /// determined by a record this short.
    RecordTooShort,
    /// First order: β's standard error is not below half of β.
    BetaNotDetermined,
    /// First order: the white-noise floor's standard error is not below half its value.
    WhiteNotDetermined,
    /// Second order: some parameter's standard error is not below half its value.
    ParametersNotDetermined,
    /// Second order: the fast pole lies above twice the Nyquist frequency; it only shapes the
    /// aliased tail.
    FastPoleAboveNyquist,
    /// Automatic choice: the second order lowers AICc by 2 but its parameters are not all
    /// determined, so the first order is selected.
    Gm2Rejected,
    /// Automatic choice: the second order does not lower AICc by 2; the first order is selected.
    Gm2AddsNothing,
    /// The selected model's χ²/dof is above 3: its standard errors are inflated by it.
    PoorChi2,
    // The identification of one axis (`analyze::analyze_axis`).
    /// Over half of consecutive epochs repeat the previous position exactly (a static-navigation
    /// mode): the error is piecewise constant, not a Gauss–Markov process.
    PositionHeld,
    /// The selected model's variance is under half the record's: most of the error varies more
    /// slowly than a segment and is not described.
    ModelExplainsLittle,
    // Filtering a log (`kalman::log::filter_log`); an identification warning about the
    // first-order fit the filter uses is passed on with its own code, its message prefixed
    // "identification: ".
    /// Identification selected the second order but its slow pole is beyond what the record
    /// shows; the filter uses the first-order fit.
    Gm2Preferred,
    /// No longer raised (the filter uses a white floor since issue 15; the code is frozen):
    /// the first-order fit had a white-noise floor, which the filter's model left out.
    WhiteFloorLeftOut,
    /// The axis' error model could not be identified (or its fit is flagged): the paper's
    /// Table 2 model is used.
    Table2Used,
    /// The velocity noise's spectrum is not flat; the filter takes it as white.
    VelocityNotWhite,
    /// The velocity noise could not be identified: the default σ_v
    /// ([`crate::model::TABLE2`]`.vel_sigma_mps`) is used.
    VelocityNotIdentified,
    /// The log has no velocity for the axis: it is filtered from its positions alone.
    NoVelocity,
    /// Epochs off the regular grid were left out.
    OffGrid,
    /// The axis is sampled more slowly than the log: it is filtered on its own grid.
    SlowerAxis,
    // Exact maximum likelihood of one series (`ml::fit_ml`); it also raises `no_convergence`
    // (the search stopped at its evaluation limit) and `parameters_not_determined` (a
    // parameter's standard error above half its value).
    /// The series' interval is not a positive number of seconds.
    IntervalInvalid,
    /// Fewer samples present than the likelihood needs (`ml::MIN_SAMPLES`).
    TooFewSamples,
    /// Every sample has the same value: no error to model.
    ConstantRecord,
    /// The estimate lies at a limit of the region searched.
    AtSearchLimit,
    /// The observed information is not positive definite: no standard errors.
    InformationSingular,
    /// The likelihood does not see a parameter (a white floor or a GM2 zero negligible at its
    /// estimate): it is held there, without a standard error.
    ParameterFlat,
    /// No model has σ and τ_e determined with a positive-definite information: the selection
    /// is made among the others.
    NoDeterminedModel,
    // bridge: the spectrum of a series with bridged gaps (`psd::welch` with `bridge_gaps_s`).
    /// Gaps were filled by linear interpolation: the bins above 1/(2·longest bridge) are biased
    /// low by about the bridged share of the segments (at most 1 %), weighted by the window.
    GapsBridged,
    // quality (issue 10): what the receiver did (`quality::receiver`); `position_held` above is
    // raised from the same definition.
    /// The receiver moved (`receiver.state` = `moving`): the errors about the mean are the
    /// vehicle's track, not the receiver's errors.
    ReceiverMoving,
    // mlwire: the PSD fit beside maximum likelihood (`analyze::analyze_axis`, `fit::fit_kind`).
    /// First order: β left the band and the refit with β held at the bound failed: the
    /// unbounded fit is reported, β is not identified.
    BoundRefitFailed,
    /// The PSD fit's and the ML fit's selected models disagree beyond their errors: σ or τ_e
    /// differ by more than three combined standard errors.
    PsdMlDisagree,
    // truth (issue 12): errors against a truth (`truth::align`).
    /// The truth has no velocity of its own (no RMC that passed, e.g. RMC lines failing their
    /// checksums): its velocity and heading come from differences of its positions.
    TruthVelocityFromDifferences,
    /// Log epochs without truth on both sides within two truth intervals: left out, not guessed.
    TruthUnmatched,
    /// No log epoch has truth: no errors against it.
    TruthNoOverlap,
    /// The log's heights and the truth's are of different kinds (ellipsoidal, above MSL).
    TruthHeightKindDiffers,
    // ensemble (issue 13): several logs of one receiver pooled (`ensemble::ensemble`).
    /// A log's spectrum stands out of the other logs' at the 1 % level: not one population.
    EnsembleLogStandsOut,
    /// The sessions' mean positions differ beyond their errors (1 %): each keeps its own mean.
    EnsembleMeansDisagree,
    /// The sessions' means agree and each log keeps its own mean: a common reference is
    /// preferred (the message gives it, and the bias of σ² each own mean causes).
    EnsembleCommonReference,
    /// The logs' talkers or sentence sets differ: perhaps not one receiver.
    EnsembleReceiversDiffer,
    // filtertruth (issue 12): the filter of a vehicle against a truth (`kalman::vehicle`).
    /// The jerk PSD q of an axis could not be identified from the truth's motion (too few
    /// runs of four consecutive grid epochs with a truth): the given or default q is used.
    TruthQNotIdentified,
}

impl WarningCode {
    /// Every kind, in declaration order (the unit test below checks it against an exhaustive
    /// match and the codes against the frozen list).
    pub const ALL: [WarningCode; 46] = [
        WarningCode::DtModelInvalid,
        WarningCode::TooFewBins,
        WarningCode::NoConvergence,
        WarningCode::NoFit,
        WarningCode::BetaAtLowerBound,
        WarningCode::BetaAtUpperBound,
        WarningCode::BetaNearNyquist,
        WarningCode::PlateauNotSeen,
        WarningCode::RecordTooShort,
        WarningCode::BetaNotDetermined,
        WarningCode::WhiteNotDetermined,
        WarningCode::ParametersNotDetermined,
        WarningCode::FastPoleAboveNyquist,
        WarningCode::Gm2Rejected,
        WarningCode::Gm2AddsNothing,
        WarningCode::PoorChi2,
        WarningCode::PositionHeld,
        WarningCode::ModelExplainsLittle,
        WarningCode::Gm2Preferred,
        WarningCode::WhiteFloorLeftOut,
        WarningCode::Table2Used,
        WarningCode::VelocityNotWhite,
        WarningCode::VelocityNotIdentified,
        WarningCode::NoVelocity,
        WarningCode::OffGrid,
        WarningCode::SlowerAxis,
        WarningCode::IntervalInvalid,
        WarningCode::TooFewSamples,
        WarningCode::ConstantRecord,
        WarningCode::AtSearchLimit,
        WarningCode::InformationSingular,
        WarningCode::ParameterFlat,
        WarningCode::NoDeterminedModel,
        // bridge
        WarningCode::GapsBridged,
        // quality
        WarningCode::ReceiverMoving,
        // mlwire
        WarningCode::BoundRefitFailed,
        WarningCode::PsdMlDisagree,
        // truth
        WarningCode::TruthVelocityFromDifferences,
        WarningCode::TruthUnmatched,
        WarningCode::TruthNoOverlap,
        WarningCode::TruthHeightKindDiffers,
        // ensemble
        WarningCode::EnsembleLogStandsOut,
        WarningCode::EnsembleMeansDisagree,
        WarningCode::EnsembleCommonReference,
        WarningCode::EnsembleReceiversDiffer,
        // filtertruth
        WarningCode::TruthQNotIdentified,
    ];
}

/// One warning: its kind, the model it is about (`model`: set only for warnings about one fit,
/// made by [`Warning::about`]), and the message. A fit's own warning (`fit::fit_bins`) begins with
/// its model, "gm1: " or "gm2: "; where another stage passes one on, it prefixes its own word and
/// keeps `code` and `model` (the filter of a log: "identification: gm1: …",
/// `kalman::log::filter_log`). So the model is read from `model`, never from the message.
#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct Warning {
    pub code: WarningCode,
    pub message: String,
    #[serde(skip_serializing_if = "Option::is_none")]
    pub model: Option<ModelKind>,
}

impl Warning {
    /// A warning about no particular model.
    pub fn new(code: WarningCode, message: impl Into<String>) -> Self {
        Warning { code, message: message.into(), model: None }
    }
    /// A warning about the fit of `model`: the message is "<model>: <text>".
    pub fn about(model: ModelKind, code: WarningCode, text: impl fmt::Display) -> Self {
        Warning { code, message: format!("{model}: {text}"), model: Some(model) }
    }
}

// mlwire: which identification an axis' model comes from (`analyze::MethodUsed`).

/// The identification method whose model an axis uses: the paper's PSD fit or exact maximum
/// likelihood.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash, PartialOrd, Ord, Serialize)]
#[serde(into = "&'static str")]
pub enum Method {
    Psd,
    Ml,
}

impl Method {
    pub const ALL: [Method; 2] = [Method::Psd, Method::Ml];
    pub fn code(self) -> &'static str {
        match self {
            Method::Psd => "psd",
            Method::Ml => "ml",
        }
    }
}

impl From<Method> for &'static str {
    fn from(m: Method) -> Self {
        m.code()
    }
}

/// Why an axis uses the method it uses (`analyze::MethodUsed::why`).
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash, PartialOrd, Ord, Serialize)]
#[serde(into = "&'static str")]
pub enum MethodReason {
    /// The PSD fit's β is determined (converged, inside its band, plateau seen, standard error
    /// below half of β): the paper's method is used.
    PsdDetermined,
    /// The PSD fit's β is not determined, and ML selected a model with σ and τ_e determined.
    MlWherePsdNot,
    /// Neither the PSD fit nor ML (not run, or without a determined model) gives a model.
    NoneDetermined,
}

impl MethodReason {
    pub const ALL: [MethodReason; 3] = [MethodReason::PsdDetermined, MethodReason::MlWherePsdNot, MethodReason::NoneDetermined];
    pub fn code(self) -> &'static str {
        match self {
            MethodReason::PsdDetermined => "psd_determined",
            MethodReason::MlWherePsdNot => "ml_where_psd_not",
            MethodReason::NoneDetermined => "none_determined",
        }
    }
}

impl From<MethodReason> for &'static str {
    fn from(m: MethodReason) -> Self {
        m.code()
    }
}

/// A [`MethodReason`] with its message.
#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct Why {
    pub code: MethodReason,
    pub message: String,
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn a_warning_is_code_message_and_model_in_json() {
        let w = Warning::about(ModelKind::Gm1, WarningCode::PlateauNotSeen, "β rests on the segment length");
        assert_eq!(
            serde_json::to_value(&w).unwrap(),
            serde_json::json!({"code": "plateau_not_seen", "message": "gm1: β rests on the segment length", "model": "gm1"})
        );
        let w = Warning::new(WarningCode::PoorChi2, "fits poorly");
        assert_eq!(serde_json::to_value(&w).unwrap(), serde_json::json!({"code": "poor_chi2", "message": "fits poorly"}));
    }

    /// The codes are a stable JSON contract (the page and scripts match on them): this list is
    /// frozen, written out here, so renaming or removing a kind fails this test. A new kind is
    /// added to `WarningCode::ALL`, the match below and the end of this list.
    #[test]
    fn warning_codes_are_unique_snake_case_and_frozen() {
        // Exhaustive: a variant missing from this match does not compile, one missing from ALL
        // fails the assertion.
        for (i, &c) in WarningCode::ALL.iter().enumerate() {
            let at = match c {
                WarningCode::DtModelInvalid => 0,
                WarningCode::TooFewBins => 1,
                WarningCode::NoConvergence => 2,
                WarningCode::NoFit => 3,
                WarningCode::BetaAtLowerBound => 4,
                WarningCode::BetaAtUpperBound => 5,
                WarningCode::BetaNearNyquist => 6,
                WarningCode::PlateauNotSeen => 7,
                WarningCode::RecordTooShort => 8,
                WarningCode::BetaNotDetermined => 9,
                WarningCode::WhiteNotDetermined => 10,
                WarningCode::ParametersNotDetermined => 11,
                WarningCode::FastPoleAboveNyquist => 12,
                WarningCode::Gm2Rejected => 13,
                WarningCode::Gm2AddsNothing => 14,
                WarningCode::PoorChi2 => 15,
                WarningCode::PositionHeld => 16,
                WarningCode::ModelExplainsLittle => 17,
                WarningCode::Gm2Preferred => 18,
                WarningCode::WhiteFloorLeftOut => 19,
                WarningCode::Table2Used => 20,
                WarningCode::VelocityNotWhite => 21,
                WarningCode::VelocityNotIdentified => 22,
                WarningCode::NoVelocity => 23,
                WarningCode::OffGrid => 24,
                WarningCode::SlowerAxis => 25,
                WarningCode::IntervalInvalid => 26,
                WarningCode::TooFewSamples => 27,
                WarningCode::ConstantRecord => 28,
                WarningCode::AtSearchLimit => 29,
                WarningCode::InformationSingular => 30,
                WarningCode::ParameterFlat => 31,
                WarningCode::NoDeterminedModel => 32,
                // bridge
                WarningCode::GapsBridged => 33,
                // quality
                WarningCode::ReceiverMoving => 34,
                // mlwire
                WarningCode::BoundRefitFailed => 35,
                WarningCode::PsdMlDisagree => 36,
                // truth
                WarningCode::TruthVelocityFromDifferences => 37,
                WarningCode::TruthUnmatched => 38,
                WarningCode::TruthNoOverlap => 39,
                WarningCode::TruthHeightKindDiffers => 40,
                // ensemble
                WarningCode::EnsembleLogStandsOut => 41,
                WarningCode::EnsembleMeansDisagree => 42,
                WarningCode::EnsembleCommonReference => 43,
                WarningCode::EnsembleReceiversDiffer => 44,
                // filtertruth
                WarningCode::TruthQNotIdentified => 45,
            };
            assert_eq!(at, i, "{c:?} is at {i} in WarningCode::ALL");
        }
        const FROZEN: [&str; 46] = [
            "dt_model_invalid",
            "too_few_bins",
            "no_convergence",
            "no_fit",
            "beta_at_lower_bound",
            "beta_at_upper_bound",
            "beta_near_nyquist",
            "plateau_not_seen",
            "record_too_short",
            "beta_not_determined",
            "white_not_determined",
            "parameters_not_determined",
            "fast_pole_above_nyquist",
            "gm2_rejected",
            "gm2_adds_nothing",
            "poor_chi2",
            "position_held",
            "model_explains_little",
            "gm2_preferred",
            "white_floor_left_out",
            "table2_used",
            "velocity_not_white",
            "velocity_not_identified",
            "no_velocity",
            "off_grid",
            "slower_axis",
            "interval_invalid",
            "too_few_samples",
            "constant_record",
            "at_search_limit",
            "information_singular",
            "parameter_flat",
            "no_determined_model",
            // bridge
            "gaps_bridged",
            // quality
            "receiver_moving",
            // mlwire
            "bound_refit_failed",
            "psd_ml_disagree",
            // truth
            "truth_velocity_from_differences",
            "truth_unmatched",
            "truth_no_overlap",
            "truth_height_kind_differs",
            // ensemble
            "ensemble_log_stands_out",
            "ensemble_means_disagree",
            "ensemble_common_reference",
            "ensemble_receivers_differ",
            // filtertruth
            "truth_q_not_identified",
        ];
        let codes: Vec<String> = WarningCode::ALL
            .iter()
            .map(|c| serde_json::to_value(c).unwrap().as_str().expect("a string").to_owned())
            .collect();
        assert_eq!(codes, FROZEN);
        let mut seen = std::collections::BTreeSet::new();
        for c in &codes {
            assert!(seen.insert(c.clone()), "code {c} twice");
            let snake = !c.is_empty()
                && c.starts_with(|ch: char| ch.is_ascii_lowercase())
                && c.chars().all(|ch| ch.is_ascii_lowercase() || ch.is_ascii_digit() || ch == '_')
                && !c.ends_with('_')
                && !c.contains("__");
            assert!(snake, "code {c} is not snake_case");
        }
    }

    /// reader (issue 10): the codes of its reasons, notes and fix kinds, frozen like the
    /// warning codes (the page and scripts match on them).
    #[test]
    fn reader_codes_are_frozen() {
        let reasons: Vec<&str> = Reason::ALL[10..14].iter().map(|r| r.code()).collect();
        assert_eq!(reasons, ["estimated_fix", "manual_fix", "simulated_fix", "mode_not_valid"]);
        let notes: Vec<&str> = Note::ALL[6..12].iter().map(|n| n.code()).collect();
        let want = ["speed_without_course", "height_above_msl", "height_kind_dropped", "gll_set_aside", "empty_input", "user_reference_against_msl"];
        assert_eq!(notes, want);
        let kinds = [
            FixKind::Gps,
            FixKind::Dgps,
            FixKind::Pps,
            FixKind::RtkFixed,
            FixKind::RtkFloat,
            FixKind::Other,
            FixKind::Estimated,
            FixKind::Manual,
            FixKind::Simulator,
            FixKind::NotValid,
        ];
        let codes: Vec<String> = kinds.iter().map(|k| serde_json::to_value(k).unwrap().as_str().unwrap().to_owned()).collect();
        let want = ["gps", "dgps", "pps", "rtk_fixed", "rtk_float", "other", "estimated", "manual", "simulator", "not_valid"];
        assert_eq!(codes, want);
        // truth (issue 12)
        let reasons: Vec<&str> = Reason::ALL[14..].iter().map(|r| r.code()).collect();
        assert_eq!(reasons, ["truth_header", "truth_bad_columns", "truth_bad_time", "truth_bad_position"]);
        let notes: Vec<&str> = Note::ALL[12..].iter().map(|n| n.code()).collect();
        assert_eq!(notes, ["truth_date_from_log", "truth_date_not_used", "truth_gpst_to_utc", "truth_time_backwards", "truth_no_height"]);
        // Every index is its position (the reader's tallies are indexed by it).
        assert!(Reason::ALL.iter().enumerate().all(|(i, r)| r.index() == i));
        assert!(Note::ALL.iter().enumerate().all(|(i, n)| *n as usize == i));
    }

    /// mlwire: the method codes are frozen like the warnings'.
    #[test]
    fn method_codes_are_frozen() {
        let codes = |v: Vec<serde_json::Value>| v.into_iter().map(|c| c.as_str().expect("a string").to_owned()).collect::<Vec<_>>();
        assert_eq!(codes(Method::ALL.iter().map(|c| serde_json::to_value(c).unwrap()).collect()), ["psd", "ml"]);
        assert_eq!(
            codes(MethodReason::ALL.iter().map(|c| serde_json::to_value(c).unwrap()).collect()),
            ["psd_determined", "ml_where_psd_not", "none_determined"]
        );
    }
}
