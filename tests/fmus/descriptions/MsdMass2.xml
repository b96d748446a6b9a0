<?xml version="1.0" encoding="UTF-8"?>
<!-- MsdMass2: mimic's built-in unit msd_mass, bit for bit: m x'' = -k x - c x' + F;
     RK4, substeps steps of h/substeps per communication step; x, v start at x0, v0.
     Value references as in `mimic describe msd_mass`. Source: src/models/MsdMass.c -->
<fmiModelDescription
  fmiVersion="2.0"
  modelName="MsdMass2"
  guid="{fde164eb-9881-47bd-ba7a-d2d30c266ab3}"
  description="mass m1 on spring k1 / damper c1 to the wall, driven by the coupling force F"
  generationTool="mimic tests/fmus (hand-written)"
  variableNamingConvention="flat"
  numberOfEventIndicators="0">
  <CoSimulation
    modelIdentifier="MsdMass2"
    canHandleVariableCommunicationStepSize="true"
    canGetAndSetFMUstate="true"
    canSerializeFMUstate="true"
    canNotUseMemoryManagementFunctions="true"/>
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
    <Category name="logStatusWarning" description="Messages that come with fmi2Warning"/>
    <Category name="logStatusError" description="Messages that come with fmi2Error"/>
    <Category name="logStatusFatal" description="Messages that come with fmi2Fatal"/>
  </LogCategories>
  <DefaultExperiment startTime="0" stopTime="10" stepSize="0.001"/>
  <ModelVariables>
    <!-- index 1 -->
    <ScalarVariable name="time" valueReference="6" causality="independent" variability="continuous" description="Simulation time">
      <Real/>
    </ScalarVariable>
    <!-- index 2 -->
    <ScalarVariable name="m" valueReference="0" causality="parameter" variability="fixed" description="Mass (must be > 0)">
      <Real unit="kg" start="1"/>
    </ScalarVariable>
    <!-- index 3 -->
    <ScalarVariable name="k" valueReference="1" causality="parameter" variability="fixed" description="Spring to the wall">
      <Real unit="N/m" start="10"/>
    </ScalarVariable>
    <!-- index 4 -->
    <ScalarVariable name="c" valueReference="2" causality="parameter" variability="fixed" description="Damper to the wall">
      <Real unit="N.s/m" start="0.1"/>
    </ScalarVariable>
    <!-- index 5 -->
    <ScalarVariable name="F" valueReference="3" causality="input" variability="continuous" description="coupling force on the mass">
      <Real unit="N" start="0"/>
    </ScalarVariable>
    <!-- index 6 -->
    <ScalarVariable name="x" valueReference="4" causality="output" variability="continuous" initial="calculated" description="Position (state); x = x0 at initialization">
      <Real unit="m"/>
    </ScalarVariable>
    <!-- index 7 -->
    <ScalarVariable name="v" valueReference="5" causality="output" variability="continuous" initial="calculated" description="Velocity (state); v = v0 at initialization">
      <Real unit="m/s"/>
    </ScalarVariable>
    <!-- index 8 -->
    <ScalarVariable name="x0" valueReference="7" causality="parameter" variability="fixed" description="Initial position">
      <Real unit="m" start="1"/>
    </ScalarVariable>
    <!-- index 9 -->
    <ScalarVariable name="v0" valueReference="8" causality="parameter" variability="fixed" description="Initial velocity">
      <Real unit="m/s" start="0"/>
    </ScalarVariable>
    <!-- index 10 -->
    <ScalarVariable name="substeps" valueReference="9" causality="parameter" variability="fixed" description="RK4 steps per communication step (0 means 1)">
      <Integer min="0" start="10"/>
    </ScalarVariable>
  </ModelVariables>
  <ModelStructure>
    <Outputs>
      <Unknown index="6" dependencies=""/>
      <Unknown index="7" dependencies=""/>
    </Outputs>
    <InitialUnknowns>
      <Unknown index="6" dependencies="8"/>
      <Unknown index="7" dependencies="9"/>
    </InitialUnknowns>
  </ModelStructure>
</fmiModelDescription>
