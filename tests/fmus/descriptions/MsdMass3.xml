<?xml version="1.0" encoding="UTF-8"?>
<!-- MsdMass3: mimic's built-in unit msd_mass, bit for bit: m x'' = -k x - c x' + F;
     RK4, substeps steps of h/substeps per communication step; x, v start at x0, v0.
     Value references as in `mimic describe msd_mass`. Source: src/models/MsdMass.c -->
<fmiModelDescription
  fmiVersion="3.0"
  modelName="MsdMass3"
  description="mass m1 on spring k1 / damper c1 to the wall, driven by the coupling force F"
  generationTool="mimic tests/fmus (hand-written)"
  instantiationToken="{2e62131a-e66e-4905-98c6-ec4c9a4befca}">
  <CoSimulation
    modelIdentifier="MsdMass3"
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
    <Float64 name="time" valueReference="6" causality="independent" variability="continuous" description="Simulation time"/>
    <Float64 name="m" valueReference="0" causality="parameter" variability="fixed" unit="kg" start="1" description="Mass (must be > 0)"/>
    <Float64 name="k" valueReference="1" causality="parameter" variability="fixed" unit="N/m" start="10" description="Spring to the wall"/>
    <Float64 name="c" valueReference="2" causality="parameter" variability="fixed" unit="N.s/m" start="0.1" description="Damper to the wall"/>
    <Float64 name="F" valueReference="3" causality="input" variability="continuous" unit="N" start="0" description="coupling force on the mass"/>
    <Float64 name="x" valueReference="4" causality="output" variability="continuous" initial="calculated" unit="m" description="Position (state); x = x0 at initialization"/>
    <Float64 name="v" valueReference="5" causality="output" variability="continuous" initial="calculated" unit="m/s" description="Velocity (state); v = v0 at initialization"/>
    <Float64 name="x0" valueReference="7" causality="parameter" variability="fixed" unit="m" start="1" description="Initial position"/>
    <Float64 name="v0" valueReference="8" causality="parameter" variability="fixed" unit="m/s" start="0" description="Initial velocity"/>
    <Int32 name="substeps" valueReference="9" causality="parameter" variability="fixed" min="0" start="10" description="RK4 steps per communication step (0 means 1)"/>
  </ModelVariables>
  <ModelStructure>
    <Output valueReference="4" dependencies=""/>
    <Output valueReference="5" dependencies=""/>
    <InitialUnknown valueReference="4" dependencies="7"/>
    <InitialUnknown valueReference="5" dependencies="8"/>
  </ModelStructure>
</fmiModelDescription>
