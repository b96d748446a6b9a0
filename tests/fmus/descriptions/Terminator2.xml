<?xml version="1.0" encoding="UTF-8"?>
<!-- Terminator2: x = time; the step that reaches t_end stops there and returns
     fmi2Discard; then fmi2GetBooleanStatus(fmi2Terminated) = true and
     fmi2GetRealStatus(fmi2LastSuccessfulTime) = t_end. Source: src/models/Terminator.c -->
<fmiModelDescription
  fmiVersion="2.0"
  modelName="Terminator2"
  guid="{9595ac02-2c8d-46a4-a8a7-f7354420dad5}"
  description="Requests the end of the simulation at t_end"
  generationTool="mimic tests/fmus (hand-written)"
  variableNamingConvention="flat"
  numberOfEventIndicators="0">
  <CoSimulation
    modelIdentifier="Terminator2"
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
  <DefaultExperiment startTime="0" stopTime="1" stepSize="0.05"/>
  <ModelVariables>
    <!-- index 1 -->
    <ScalarVariable name="time" valueReference="0" causality="independent" variability="continuous" description="Simulation time">
      <Real/>
    </ScalarVariable>
    <!-- index 2 -->
    <ScalarVariable name="x" valueReference="1" causality="output" variability="continuous" initial="calculated" description="x = time">
      <Real/>
    </ScalarVariable>
    <!-- index 3 -->
    <ScalarVariable name="t_end" valueReference="2" causality="parameter" variability="fixed" description="Time at which the FMU terminates the simulation">
      <Real start="0.35"/>
    </ScalarVariable>
  </ModelVariables>
  <ModelStructure>
    <Outputs>
      <Unknown index="2" dependencies=""/>
    </Outputs>
    <InitialUnknowns>
      <Unknown index="2" dependencies=""/>
    </InitialUnknowns>
  </ModelStructure>
</fmiModelDescription>
