<?xml version="1.0" encoding="UTF-8"?>
<!-- MsdCoupled2: mimic's built-in unit msd_coupled, bit for bit:
     m x'' = -k x - c x' - F, F = kc (x - x_in) + cc (x' - v_in) (direct feedthrough,
     recomputed after every set, every step and at initialization); RK4, substeps steps
     of h/substeps per communication step; x, v start at x0, v0.
     Value references as in `mimic describe msd_coupled`. Source: src/models/MsdCoupled.c -->
<fmiModelDescription
  fmiVersion="2.0"
  modelName="MsdCoupled2"
  guid="{37d90085-21d4-4c1e-9f2b-3fd8b04d4d0a}"
  description="mass m2 on spring k2 / damper c2, coupled to mass 1 by kc / cc; outputs the coupling force"
  generationTool="mimic tests/fmus (hand-written)"
  variableNamingConvention="flat"
  numberOfEventIndicators="0">
  <CoSimulation
    modelIdentifier="MsdCoupled2"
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
    <ScalarVariable name="time" valueReference="10" causality="independent" variability="continuous" description="Simulation time">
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
    <ScalarVariable name="kc" valueReference="3" causality="parameter" variability="fixed" description="Coupling spring">
      <Real unit="N/m" start="100"/>
    </ScalarVariable>
    <!-- index 6 -->
    <ScalarVariable name="cc" valueReference="4" causality="parameter" variability="fixed" description="Coupling damper">
      <Real unit="N.s/m" start="1"/>
    </ScalarVariable>
    <!-- index 7 -->
    <ScalarVariable name="x_in" valueReference="5" causality="input" variability="continuous" description="position of mass 1">
      <Real unit="m" start="0"/>
    </ScalarVariable>
    <!-- index 8 -->
    <ScalarVariable name="v_in" valueReference="6" causality="input" variability="continuous" description="velocity of mass 1">
      <Real unit="m/s" start="0"/>
    </ScalarVariable>
    <!-- index 9 -->
    <ScalarVariable name="F" valueReference="7" causality="output" variability="continuous" initial="calculated" description="coupling force on mass 1">
      <Real unit="N"/>
    </ScalarVariable>
    <!-- index 10 -->
    <ScalarVariable name="x" valueReference="8" causality="output" variability="continuous" initial="calculated" description="Position (state); x = x0 at initialization">
      <Real unit="m"/>
    </ScalarVariable>
    <!-- index 11 -->
    <ScalarVariable name="v" valueReference="9" causality="output" variability="continuous" initial="calculated" description="Velocity (state); v = v0 at initialization">
      <Real unit="m/s"/>
    </ScalarVariable>
    <!-- index 12 -->
    <ScalarVariable name="x0" valueReference="11" causality="parameter" variability="fixed" description="Initial position">
      <Real unit="m" start="0"/>
    </ScalarVariable>
    <!-- index 13 -->
    <ScalarVariable name="v0" valueReference="12" causality="parameter" variability="fixed" description="Initial velocity">
      <Real unit="m/s" start="0"/>
    </ScalarVariable>
    <!-- index 14 -->
    <ScalarVariable name="substeps" valueReference="13" causality="parameter" variability="fixed" description="RK4 steps per communication step (0 means 1)">
      <Integer min="0" start="10"/>
    </ScalarVariable>
  </ModelVariables>
  <ModelStructure>
    <Outputs>
      <Unknown index="9" dependencies="7 8"/>
      <Unknown index="10" dependencies=""/>
      <Unknown index="11" dependencies=""/>
    </Outputs>
    <InitialUnknowns>
      <Unknown index="9" dependencies="5 6 7 8 12 13"/>
      <Unknown index="10" dependencies="12"/>
      <Unknown index="11" dependencies="13"/>
    </InitialUnknowns>
  </ModelStructure>
</fmiModelDescription>
