<?xml version="1.0" encoding="UTF-8"?>
<!-- VanDerPol2: x0' = x1, x1' = mu (1 - x0^2) x1 - x0; fixed-step RK4 with 10
     substeps of h/10 per communication step. Source: src/models/VanDerPol.c -->
<fmiModelDescription
  fmiVersion="2.0"
  modelName="VanDerPol2"
  guid="{c7aec890-9640-4498-9e4f-67917d5fc602}"
  description="Van der Pol oscillator (RK4, 10 substeps per communication step)"
  generationTool="mimic tests/fmus (hand-written)"
  variableNamingConvention="flat"
  numberOfEventIndicators="0">
  <CoSimulation
    modelIdentifier="VanDerPol2"
    canHandleVariableCommunicationStepSize="true"
    canGetAndSetFMUstate="true"
    canSerializeFMUstate="true"
    canNotUseMemoryManagementFunctions="true"/>
  <LogCategories>
    <Category name="logEvents" description="Debug messages (sent only with loggingOn)"/>
    <Category name="logStatusWarning" description="Messages that come with fmi2Warning"/>
    <Category name="logStatusError" description="Messages that come with fmi2Error"/>
    <Category name="logStatusFatal" description="Messages that come with fmi2Fatal"/>
  </LogCategories>
  <DefaultExperiment startTime="0" stopTime="20" stepSize="0.1"/>
  <ModelVariables>
    <!-- index 1 -->
    <ScalarVariable name="time" valueReference="0" causality="independent" variability="continuous" description="Simulation time">
      <Real/>
    </ScalarVariable>
    <!-- index 2 -->
    <ScalarVariable name="x0" valueReference="1" causality="output" variability="continuous" initial="exact" description="Position (state)">
      <Real start="2"/>
    </ScalarVariable>
    <!-- index 3 -->
    <ScalarVariable name="x1" valueReference="2" causality="output" variability="continuous" initial="exact" description="Velocity (state)">
      <Real start="0"/>
    </ScalarVariable>
    <!-- index 4 -->
    <ScalarVariable name="mu" valueReference="3" causality="parameter" variability="fixed" description="Damping">
      <Real start="1"/>
    </ScalarVariable>
  </ModelVariables>
  <ModelStructure>
    <Outputs>
      <Unknown index="2" dependencies=""/>
      <Unknown index="3" dependencies=""/>
    </Outputs>
  </ModelStructure>
</fmiModelDescription>
