<?xml version="1.0" encoding="UTF-8"?>
<!-- Dahlquist2: x' = -k x, x(0) = x0; one explicit Euler step per communication step,
     so after n steps of size h: x = x0 (1 - k h)^n. Source: src/models/Dahlquist.c -->
<fmiModelDescription
  fmiVersion="2.0"
  modelName="Dahlquist2"
  guid="{65858cea-6e6c-4d1c-ab41-f64346ad4e1b}"
  description="Dahlquist test equation x' = -k x (explicit Euler)"
  generationTool="mimic tests/fmus (hand-written)"
  variableNamingConvention="flat"
  numberOfEventIndicators="0">
  <CoSimulation
    modelIdentifier="Dahlquist2"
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
  <DefaultExperiment startTime="0" stopTime="10" stepSize="0.1"/>
  <ModelVariables>
    <!-- index 1 -->
    <ScalarVariable name="time" valueReference="0" causality="independent" variability="continuous" description="Simulation time">
      <Real/>
    </ScalarVariable>
    <!-- index 2 -->
    <ScalarVariable name="x" valueReference="1" causality="output" variability="continuous" initial="calculated" description="State; x = x0 at initialization">
      <Real/>
    </ScalarVariable>
    <!-- index 3 -->
    <ScalarVariable name="k" valueReference="2" causality="parameter" variability="fixed" description="Decay rate">
      <Real start="1"/>
    </ScalarVariable>
    <!-- index 4 -->
    <ScalarVariable name="x0" valueReference="3" causality="parameter" variability="fixed" description="Initial value of x">
      <Real start="1"/>
    </ScalarVariable>
  </ModelVariables>
  <ModelStructure>
    <Outputs>
      <Unknown index="2" dependencies=""/>
    </Outputs>
    <InitialUnknowns>
      <Unknown index="2" dependencies="4"/>
    </InitialUnknowns>
  </ModelStructure>
</fmiModelDescription>
