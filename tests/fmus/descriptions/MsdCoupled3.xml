<?xml version="1.0" encoding="UTF-8"?>
<!-- MsdCoupled3: mimic's built-in unit msd_coupled, bit for bit:
     m x'' = -k x - c x' - F, F = kc (x - x_in) + cc (x' - v_in) (direct feedthrough,
     recomputed after every set, every step and at initialization); RK4, substeps steps
     of h/substeps per communication step; x, v start at x0, v0.
     Value references as in `mimic describe msd_coupled`. Source: src/models/MsdCoupled.c -->
<fmiModelDescription
  fmiVersion="3.0"
  modelName="MsdCoupled3"
  description="mass m2 on spring k2 / damper c2, coupled to mass 1 by kc / cc; outputs the coupling force"
  generationTool="mimic tests/fmus (hand-written)"
  instantiationToken="{06715f33-330b-4949-8a8c-a931c3eb0e63}">
  <CoSimulation
    modelIdentifier="MsdCoupled3"
    canHandleVariableCommunicationStepSize="true"
    canGetAndSetFMUState="true"
    canSerializeFMUState="true"/>
  <UnitDefinitions>
    <Unit name="N"/>
    <Unit name="N.s/m"/>
    <Unit name="N/m"/>
    <Unit name="kg"/>
    <Unit name="m"/>
    <Unit name="m/s"/>
  </UnitDefinitions>
  <LogCategories>
    <Category name="logEvents" description="Debug messages (sent only with loggingOn)"/>
    <Category name="logStatusWarning" description="Messages that come with fmi3Warning"/>
    <Category name="logStatusError" description="Messages that come with fmi3Error"/>
    <Category name="logStatusFatal" description="Messages that come with fmi3Fatal"/>
  </LogCategories>
  <DefaultExperiment startTime="0" stopTime="10" stepSize="0.001"/>
  <ModelVariables>
    <Float64 name="time" valueReference="10" causality="independent" variability="continuous" description="Simulation time"/>
    <Float64 name="m" valueReference="0" causality="parameter" variability="fixed" unit="kg" start="1" description="Mass (must be > 0)"/>
    <Float64 name="k" valueReference="1" causality="parameter" variability="fixed" unit="N/m" start="10" description="Spring to the wall"/>
    <Float64 name="c" valueReference="2" causality="parameter" variability="fixed" unit="N.s/m" start="0.1" description="Damper to the wall"/>
    <Float64 name="kc" valueReference="3" causality="parameter" variability="fixed" unit="N/m" start="100" description="Coupling spring"/>
    <Float64 name="cc" valueReference="4" causality="parameter" variability="fixed" unit="N.s/m" start="1" description="Coupling damper"/>
    <Float64 name="x_in" valueReference="5" causality="input" variability="continuous" unit="m" start="0" description="position of mass 1"/>
    <Float64 name="v_in" valueReference="6" causality="input" variability="continuous" unit="m/s" start="0" description="velocity of mass 1"/>
    <Float64 name="F" valueReference="7" causality="output" variability="continuous" initial="calculated" unit="N" description="coupling force on mass 1"/>
    <Float64 name="x" valueReference="8" causality="output" variability="continuous" initial="calculated" unit="m" description="Position (state); x = x0 at initialization"/>
    <Float64 name="v" valueReference="9" causality="output" variability="continuous" initial="calculated" unit="m/s" description="Velocity (state); v = v0 at initialization"/>
    <Float64 name="x0" valueReference="11" causality="parameter" variability="fixed" unit="m" start="0" description="Initial position"/>
    <Float64 name="v0" valueReference="12" causality="parameter" variability="fixed" unit="m/s" start="0" description="Initial velocity"/>
    <Int32 name="substeps" valueReference="13" causality="parameter" variability="fixed" min="0" start="10" description="RK4 steps per communication step (0 means 1)"/>
  </ModelVariables>
  <ModelStructure>
    <Output valueReference="7" dependencies="5 6"/>
    <Output valueReference="8" dependencies=""/>
    <Output valueReference="9" dependencies=""/>
    <InitialUnknown valueReference="7" dependencies="3 4 5 6 11 12"/>
    <InitialUnknown valueReference="8" dependencies="11"/>
    <InitialUnknown valueReference="9" dependencies="12"/>
  </ModelStructure>
</fmiModelDescription>
